#!/bin/sh
# run_rough_600k, the specialists' starting point, evaluated as they are:
# on each terrain's train layout with the sweep's evaluation seed, and on
# mixed with the cards' seed (100 episodes each).
set -e
out=docs/runs/specialists_reference
mkdir -p $out
for t in hurdles gaps stairs; do
  python launch/evaluate.py --checkpoint=checkpoints/rough/run_rough_600k.pt --task=$t \
      --layout=train --episodes=100 --seed=12345 --json=$out/run_rough_600k_on_$t.json
done
python launch/evaluate.py --checkpoint=checkpoints/rough/run_rough_600k.pt --task=mixed \
    --layout=train --episodes=100 --seed=54321 --json=$out/run_rough_600k_on_mixed.json
