# Simulated robot and camera processes arrive with the simulation issue.
