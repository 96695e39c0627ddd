#!/bin/bash
# Learning quality of bf16 matmuls ('medium') vs fp32 ('highest'): DDPG on run.
cd "$(dirname "$0")/../.."
source /work/venv/bin/activate
for seed in 0 1; do for p in highest medium; do
  python launch/train.py --task=run --agent=ddpg --seed=$seed \
    --config.total_steps=40000 --config.eval_every=10000 --config.eval_episodes=5 \
    --config.matmul_precision=$p --workdir=runs/precision/${p}_s$seed --resume
done; done
