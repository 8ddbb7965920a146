# The open peers' assistance in this system's terms (Gottardi et al., improved-apf, whose goal
# predictor is Javdani's: run it with `--method javdani`): every goal pulls with a unit vector
# weighted by its probability (a conical potential blended over the goals, at our 12 N
# saturation), with neither the agreement gate nor the confidence scale. Their obstacle
# repulsion and escape points act on obstacles apart from the goals: `repulsion:` is the
# nearest here. Every key not set keeps the shipped value (config/intentguide.yaml).
#   intentguide experiment completion-time --method javdani --config config/peers_improved_apf.yaml --out OUT
potential:
  kind: conical
  k: 12
agreement:
  enabled: false
blend_goals: true
shaping:
  confidence_scaling: false
