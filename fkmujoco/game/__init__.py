"""Free-kick game logic: defenses, plans, receiver choice, rules (pure numpy)."""
