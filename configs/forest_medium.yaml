# The paper's medium forest: 150 pillars in 26 x 20 x 3 m (Table I). The map is drawn from the run's
# "map" stream, so it changes with sim.seed and never otherwise.
include: [world]
world:
  source: random_forest
  random_forest:
    pillars: 150
