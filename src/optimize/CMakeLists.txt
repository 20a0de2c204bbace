# The paper's edge-swap optimiser: swap rules, greedy, annealing. Core only.
tinopt_layer(optimize
  FILES anneal.cpp greedy.cpp optimize.cpp pilot.cpp regions.cpp swap.cpp
  PUBLIC tinopt_core)
