# The paper's target (section V): 5 non-coplanar dots. Positions are in the target frame O
# (paper Fig. 2): origin at feature 5, +x towards feature 1, the xy-plane through feature 4
# (on the +y side), z = x cross y. Units: m.
# dot_diameter (m) is for the renderer: distinct sizes let the tracker tell the dots apart by
# their image areas. Feature 3 stands 31 mm above the others, so it looks larger than it is
# from above: its dot is the largest, and the image-area ratios of consecutive sizes stay
# above 1.17 from 0.15 m to 0.4 m.
features:
  - {label: 1, position: [0.06334, 0.0, 0.0], dot_diameter: 0.0060}
  - {label: 2, position: [0.06017, 0.015, -0.01171], dot_diameter: 0.0070}
  - {label: 3, position: [0.03259, -0.00206, 0.03084], dot_diameter: 0.0110}
  - {label: 4, position: [0.02508, 0.03757, 0.0], dot_diameter: 0.0080}
  - {label: 5, position: [0.0, 0.0, 0.0], dot_diameter: 0.0090}
frame: {origin: 5, axis: 1, plane: 4}
