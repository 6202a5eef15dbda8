# Sensitivity run beside Table 1: paper.yaml with the reward heads' minibatch at 64 labels
# instead of the seed's 256 (4x the AdamW steps: 1,500 labels give 6 steps per epoch at 256).
base: ../paper.yaml
reward_heads: {batch: 64}
