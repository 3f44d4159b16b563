# The paper's target cut down to the three features that define its frame (offline studies
# of p = 3 only; config/target.yaml is the target the sims render). Units: m.
features:
  - {label: 1, position: [0.06334, 0.0, 0.0], dot_diameter: 0.0060}
  - {label: 4, position: [0.02508, 0.03757, 0.0], dot_diameter: 0.0080}
  - {label: 5, position: [0.0, 0.0, 0.0], dot_diameter: 0.0090}
frame: {origin: 5, axis: 1, plane: 4}
