"""DDPG training throughput: this project against stable-baselines3.

Both train on this project's `run` task (0.05 s control step) with one
gradient update per env step, batch 256, 256x256 actor and critic, the same
torch and thread count; repeats alternate between the two so machine noise
hits both alike. Steps/s are measured after `--warmup` steps (the random
phase before learning) and `--untimed` learning steps (where the compiled
update compiles), over `--steps` learning steps.

stable-baselines3 is not a project dependency: `--setup` makes a virtual
environment of its own (benchmarks/.venv-sb3) with SB3 and this project.

    python benchmarks/train_speed.py --setup         # once, about a minute
    python benchmarks/train_speed.py --repeats 3 --threads 2

Ours runs in each of `--variants`, a float32 matmul precision (the
experiment config's `matmul_precision`), with `+compiled` for the update
compiled into one graph (`config.agent.compile_update`), e.g.
`--variants medium medium+compiled`.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import textwrap

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, 'benchmarks', '.venv-sb3')
PYTHON = os.path.join(VENV, 'bin', 'python')

_COMMON = textwrap.dedent('''
    import json, sys, time
    import numpy as np, torch
    import hier_composer
    warmup, untimed, steps, threads = (int(a) for a in sys.argv[1:5])
    precision, _, compiled = sys.argv[5].partition('+')
    torch.set_num_threads(threads)
    env = hier_composer.load('run', random_state=0)
''')

OURS = _COMMON + textwrap.dedent('''
    from hier_composer.agents.core import Transition
    from hier_composer.agents.ddpg import DDPG
    from hier_composer.agents import ddpg_config as ddpg_config
    torch.set_float32_matmul_precision(precision)
    config = ddpg_config.get_config()
    config.update(random_steps=warmup, learning_starts=warmup, batch_size=256,
                  hidden_sizes=(256, 256), updates_per_step=1,
                  compile_update=compiled == 'compiled')
    agent = DDPG(env.observation_spec(), env.action_spec(), config, 0)
    ts = env.reset()
    for i in range(warmup + untimed + steps):
        if i == warmup + untimed:
            start = time.perf_counter()
        action = agent.select_action(ts.observation, explore=True)
        nxt = env.step(action)
        agent.observe(Transition(ts.observation, action, nxt.reward, nxt.discount,
                                 nxt.observation, nxt.last()))
        agent.update()
        ts = env.reset() if nxt.last() else nxt
    print(json.dumps({'steps_per_second': steps / (time.perf_counter() - start)}))
''')

SB3 = _COMMON + textwrap.dedent('''
    import gymnasium as gym
    from stable_baselines3 import DDPG
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise
    from hier_composer.agents.observations import ObservationFlattener

    class GymRun(gym.Env):
        """The same dm_env task, flattened the same way."""
        def __init__(self, env):
            self.env = env
            self.flatten = ObservationFlattener(env.observation_spec())
            self.observation_space = gym.spaces.Box(-np.inf, np.inf, (self.flatten.size,), np.float32)
            self.action_space = gym.spaces.Box(-1.0, 1.0, (6,), np.float32)
        def reset(self, seed=None, options=None):
            return self.flatten(self.env.reset().observation), {}
        def step(self, action):
            ts = self.env.step(action)
            return self.flatten(ts.observation), ts.reward, False, ts.last(), {}

    class Clock(BaseCallback):
        def _on_step(self):
            if self.num_timesteps == warmup + untimed:
                self.start = time.perf_counter()
            return True

    model = DDPG('MlpPolicy', GymRun(env), learning_rate=3e-4, buffer_size=1_000_000,
                 learning_starts=warmup, batch_size=256, tau=0.005, gamma=0.99,
                 train_freq=1, gradient_steps=1,
                 action_noise=NormalActionNoise(np.zeros(6), 0.1 * np.ones(6)),
                 policy_kwargs=dict(net_arch=[256, 256]), seed=0, device='cpu')
    clock = Clock()
    model.learn(total_timesteps=warmup + untimed + steps, callback=clock)
    print(json.dumps({'steps_per_second': steps / (time.perf_counter() - clock.start)}))
''')


def setup():
  subprocess.run([sys.executable, '-m', 'venv', VENV], check=True)
  pip = [PYTHON, '-m', 'pip', 'install', '-q']
  subprocess.run(pip + ['-r', os.path.join(ROOT, 'requirements.txt')], check=True)
  subprocess.run(pip + ['stable-baselines3', 'gymnasium'], check=True)
  subprocess.run(pip + ['-e', ROOT], check=True)


def _run(code, args, variant='highest'):
  env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
  out = subprocess.run([PYTHON, '-c', code, str(args.warmup), str(args.untimed),
                        str(args.steps), str(args.threads), variant], cwd=ROOT, env=env, check=True,
                       capture_output=True, text=True).stdout
  return json.loads(out.strip().splitlines()[-1])['steps_per_second']


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--setup', action='store_true')
  parser.add_argument('--repeats', type=int, default=3)
  parser.add_argument('--warmup', type=int, default=1000)
  parser.add_argument('--untimed', type=int, default=100,
                      help='learning steps before the clock starts')
  parser.add_argument('--steps', type=int, default=2000)
  parser.add_argument('--threads', type=int, default=2)
  parser.add_argument('--variants', nargs='+', default=['highest', 'medium'],
                      help="ours at these float32 matmul precisions, '+compiled' "
                           'for the compiled update')
  args = parser.parse_args()
  if args.setup:
    setup()
  if not os.path.exists(PYTHON):
    sys.exit(f'error: {VENV} is missing: run with --setup first')
  reference = 'stable-baselines3 DDPG'
  runs = {reference: lambda: _run(SB3, args)}
  for variant in args.variants:
    runs[f'hier-composer DDPG, {variant}'] = lambda v=variant: _run(OURS, args, v)
  rates = {name: [] for name in runs}
  for _ in range(args.repeats):
    for name, run in runs.items():
      rates[name].append(run())
  median = {k: statistics.median(v) for k, v in rates.items()}
  for name, values in rates.items():
    print(f'{name:34s} {median[name]:7.1f} env steps/s  {median[name] / median[reference]:.2f}x'
          f'  (runs: {", ".join(f"{v:.1f}" for v in values)})')
  print(f'({args.threads} torch threads, {args.steps} learning steps after '
        f'{args.warmup} warm-up and {args.untimed} untimed learning steps, median of '
        f'{args.repeats}; SB3 uses fp32 matmuls)')


if __name__ == '__main__':
  main()
