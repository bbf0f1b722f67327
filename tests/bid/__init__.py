"""BID tests: planner, controller, plant, closed loop (Englsberger et al.)."""
