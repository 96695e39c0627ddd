"""The meta-controller over the rough-ground library (checkpoints/rough/):
primitives pre-trained on the generic `rough` task (TD3 switches, observing
the next feature ahead), frozen, 5 seeds on the training course, 200k env
steps each, evaluated like Table 1 (100 episodes on `train` and `shifted`).
fp32 matmuls, as the Table 1 runs it is compared with."""

from launch.sweeps import meta_variant

LIBRARY = ('checkpoints/rough/run_rough.pt', 'checkpoints/rough/jump_far_rough.pt',
           'checkpoints/rough/run_td3.pt')


def get_sweep():
  return meta_variant(200_000, {'option_paths': LIBRARY}, eval_every=20_000)
