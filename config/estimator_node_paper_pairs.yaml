# The estimator process with config/estimator_paper_pairs.yaml (one model-update pair every 60 frames)
# instead of estimator_all_images.yaml: the closed loop as it landed, for docs/RESULTS.md.
extends: estimator_node.yaml
estimator: estimator_paper_pairs.yaml
