shaping:
  gain: 2
       # pÿÿÿÿÿÿitcing:
?  gain: 2
ce
  goaL