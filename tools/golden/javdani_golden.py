#!/usr/bin/python3
"""Golden probabilities of Javdani's goal inference as the open shared-control peers run it
(ada_assistance_policy's Huber assistance policy and goal predictor, as in Gottardi et al.'s
improved-apf), for the `javdani` method's golden test:
    python3 tools/golden/javdani_golden.py > tests/data/javdani_golden.json

Written from the published algorithm, independently of the C++ (which this does not read):
per update the user's action u (here the hand's velocity from the poses, low-passed over
0.1 s) applied for 0.1 s predicts x' = x + 0.1 u; each goal's log-probability gains V(x) - Q,
Q = cost(x) + V(x'), with the Huber value of the distance to the goal; then log-normalisation
(logsumexp) and the clip of the largest probability to 0.99 in log space. The trajectory:
3 goals, 100 Hz, a hand that heads toward goal 1, bends away to goal 0, slows and rests 3 cm
from it (the rest is where the per-update cost favours the nearby goal)."""
import json
import math

# The peers' constants (HuberAssistancePolicy, AssistancePolicyOneTarget, AssistancePolicy,
# GoalPredictorAssistance).
LINEAR, DELTA, CONSTANT = 1.5, 0.10, 0.1
LINEAR_TOTAL = LINEAR + CONSTANT
QUADRATIC = LINEAR / DELTA
LINEAR_SUBTRACT = LINEAR * DELTA * 0.5
COST_TIME = 0.01  # ACTION_APPLY_TIME of one target's cost
LOOKAHEAD = 0.1  # ACTION_APPLY_TIME of the future state
CAP = 0.99
VELOCITY_TAU = 0.1  # ours: the hand's velocity stands in for the joystick command


def value(d):
    if d <= DELTA:
        return 0.5 * QUADRATIC * d * d + CONSTANT * d
    return 0.6 * (LINEAR_TOTAL * d - LINEAR_SUBTRACT)


def cost(d):
    if d > DELTA:
        return COST_TIME * LINEAR_TOTAL
    return COST_TIME * (QUADRATIC * d + CONSTANT)


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def logsumexp(v):
    m = max(v)
    return m + math.log(sum(math.exp(x - m) for x in v))


def clip(logp):
    i = max(range(len(logp)), key=lambda k: logp[k])
    if logp[i] <= math.log(CAP):
        return logp
    diff_per = (math.exp(logp[i]) - CAP) / (len(logp) - 1)
    out = [x + math.log(1.0 + diff_per / math.exp(x)) for x in logp]
    out[i] = math.log(CAP)
    return out


def trajectory():
    goals = [[0.55, 0.10, 0.05], [0.50, -0.15, 0.08], [0.30, 0.35, 0.05]]
    start = [0.20, 0.0, 0.30]
    mid = [start[j] + (goals[1][j] - start[j]) * 0.5 for j in range(3)]  # half way to goal 1
    end = [goals[0][j] + (0.03 if j == 2 else 0.0) for j in range(3)]  # 3 cm over goal 0
    rows = []
    for i in range(600):
        t = i * 0.01
        s = min(t / 2.5, 1.0)
        blend = s * s * (3 - 2 * s)  # smoothstep: the hand eases in and out
        if blend < 0.5:
            x = [start[j] + (goals[1][j] - start[j]) * blend for j in range(3)]
        else:  # past half way the path bends to goal 0
            w = 2 * blend - 1
            x = [mid[j] + (end[j] - mid[j]) * w for j in range(3)]
        rows.append((t, x))
    return goals, rows


def main():
    goals, rows = trajectory()
    n = len(goals)
    logp = [-math.log(n)] * n
    velocity = [0.0, 0.0, 0.0]
    last = None
    out = []
    for t, x in rows:
        if last is not None:
            dt = t - last[0]
            a = dt / (VELOCITY_TAU + dt)
            velocity = [velocity[j] + a * ((x[j] - last[1][j]) / dt - velocity[j]) for j in range(3)]
        last = (t, x)
        after = [x[j] + LOOKAHEAD * velocity[j] for j in range(3)]
        for k, g in enumerate(goals):
            v = value(dist(g, x))
            q = cost(dist(g, x)) + value(dist(g, after))
            logp[k] += v - q
        z = logsumexp(logp)
        logp = clip([l - z for l in logp])
        out.append([math.exp(l) for l in logp])
    print(json.dumps({"generator": "tools/golden/javdani_golden.py", "goals": goals,
                      "t": [r[0] for r in rows], "ee": [r[1] for r in rows], "p": out}, indent=None))


if __name__ == "__main__":
    main()
