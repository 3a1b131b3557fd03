"""Robot skills: ball prediction, interception, defensive targets (pure numpy)."""
