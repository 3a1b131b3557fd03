"""The paper's experiments in the simulation: true reward maps, learning, figures."""
