"""Aggregation of sweep folders: tables, variant names, sample cost, archive."""

import json
import os

import pytest

from hier_composer.agents.meta_config import ROUGH_600K_LIBRARY
from hier_composer.agents.meta_config import ROUGH_LIBRARY
from hier_composer.launch import plot
from hier_composer.launch.results import methods
from hier_composer.launch.results import run_files
from hier_composer.launch.results import tables
from hier_composer.launch.sweeps import COURSE_BASELINE


def _fake_run(sweep_dir, name, agent, layout, returns_by_layout, agent_config=None, task=None):
  run_dir = sweep_dir / name
  run_dir.mkdir(parents=True)
  (run_dir / 'run.json').write_text(json.dumps({'agent': agent, 'layout': layout}))
  if agent_config is not None:
    (run_dir / 'config.json').write_text(json.dumps({'agent': agent_config, 'task': task or {}}))
  for eval_layout, returns in returns_by_layout.items():
    (run_dir / f'eval_{eval_layout}.json').write_text(json.dumps(
        {'returns': returns, 'distance_mean': 10.0, 'blocks_cleared_mean': 1.0,
         'stuck_on_block_mean': 0.0, 'upside_down_mean': 0.5}))


def test_aggregate_matches_the_runs(tmp_path):
  _fake_run(tmp_path, 'a0', 'dqn_meta', 'train', {'train': [10, 20], 'shifted': [1, 3]})
  _fake_run(tmp_path, 'a1', 'dqn_meta', 'train', {'train': [30, 40], 'shifted': [5, 7]})
  _fake_run(tmp_path, 'b0', 'ddpg', 'train', {'train': [0, 2], 'shifted': [0, 0]})
  groups = methods.collect(tmp_path)
  markdown, rows = tables.table(groups)
  meta = rows[('dqn_meta (trained on train)', 'train')]
  assert meta['return_mean'] == 25.0 and meta['episodes'] == 4 and meta['runs'] == 2
  assert meta['return_std'] == pytest.approx(11.1803, abs=1e-4)
  assert meta['per_run'] == [15.0, 35.0] and meta['iqm'] == 25.0
  assert rows[('ddpg (trained on train)', 'shifted')]['return_mean'] == 0.0
  assert '| shifted | 0.00 | ddpg (trained on train) | dqn_meta (trained on train) |' in markdown
  assert '25.0 +- 11.2' in markdown
  with pytest.raises(ValueError, match='no finished runs'):
    methods.collect(tmp_path / 'empty')
  assert 'fell in a pit' not in markdown  # no run ended in a pit


def test_the_table_counts_falls_into_pits_where_some_episode_ended_in_one(tmp_path):
  _fake_run(tmp_path, 'a0', 'dqn_meta', 'train', {'train': [10, 20]})
  gaps = tmp_path / 'a0' / 'eval_train.json'
  gaps.write_text(json.dumps(dict(json.loads(gaps.read_text()), fell_in_gap_mean=0.25)))
  _fake_run(tmp_path, 'b0', 'ddpg', 'train', {'train': [0, 2]})
  header, rule, *rows = tables.table(methods.collect(tmp_path))[0].split('\n\n')[0].splitlines()
  assert header.endswith('| upside down | fell in a pit |') and rule.count('---') == 11
  assert rows[1].startswith('| dqn_meta (trained on train) |') and rows[1].endswith('| 0.50 | 0.25 |')
  assert rows[0].endswith('| 0.50 | nan |')  # its evaluation predates the metric


def test_archive_copies_the_small_files_only(tmp_path):
  _fake_run(tmp_path / 'sweep', 'a0', 'dqn_meta', 'train', {'train': [1, 2]})
  (tmp_path / 'sweep' / 'a0' / 'checkpoint.pt').write_bytes(b'x' * 100)
  (tmp_path / 'sweep' / 'a0' / 'result.json').write_text('{}')
  # Written before run.json listed its evaluations, and still training.
  _fake_run(tmp_path / 'sweep', 'a1', 'dqn_meta', 'train', {})
  run_files.archive(tmp_path / 'sweep', tmp_path / 'docs')
  assert os.listdir(tmp_path / 'docs' / 'sweep') == ['a0']
  assert sorted(os.listdir(tmp_path / 'docs' / 'sweep' / 'a0')) == [
      'eval_train.json', 'result.json', 'run.json']


def test_unfinished_runs_are_left_out_of_the_tables_and_the_archive(tmp_path, capsys):
  for name in ('done', 'evaluating', 'training'):
    _fake_run(tmp_path / 'sweep', name, 'ddpg', 'train', {'train': [1.0, 3.0]})
    spec = tmp_path / 'sweep' / name / 'run.json'
    spec.write_text(json.dumps(dict(json.loads(spec.read_text()),
                                    evaluate_on=['train', 'shifted'])))
  for name in ('done', 'evaluating'):
    (tmp_path / 'sweep' / name / 'result.json').write_text('{}')
  (tmp_path / 'sweep' / 'done' / 'eval_shifted.json').write_text(json.dumps({'returns': [5.0]}))
  groups = methods.collect(tmp_path / 'sweep')
  assert [r['run'] for r in groups[('ddpg (trained on train)', 'train')]] == [
      str(tmp_path / 'sweep' / 'done')]
  assert 'evaluating: left out of the tables, unfinished (no eval_shifted.json)' in (
      capsys.readouterr().err)
  run_files.archive(tmp_path / 'sweep', tmp_path / 'docs')
  assert os.listdir(tmp_path / 'docs' / 'sweep') == ['done']


def test_aggregate_pools_sweeps_and_names_the_variants(tmp_path):
  meta = {'name': 'dqn_meta', 'steps_per_option': 10, 'interrupt_every': 0,
          'finetune': {'enabled': False}}
  _fake_run(tmp_path / 'frozen', 's0', 'dqn_meta', 'train', {'train': [1, 2]}, meta)
  _fake_run(tmp_path / 'tuned', 's0', 'dqn_meta', 'train', {'train': [3, 4]},
            dict(meta, finetune={'enabled': True}))
  _fake_run(tmp_path / 'cut', 's0', 'dqn_meta', 'train', {'train': [5, 6]},
            dict(meta, interrupt_every=5))
  # Fine-tuning settings other than the defaults name their own variant;
  # a speed setting (the compiled update) does not.
  _fake_run(tmp_path / 'fast', 's0', 'dqn_meta', 'train', {'train': [7]},
            dict(meta, finetune={'enabled': True, 'actor_lr': 3e-4, 'critic_lr': 3e-4,
                                 'critic_warmup': 5_000}))
  _fake_run(tmp_path / 'more', 's0', 'dqn_meta', 'train', {'train': [8]},
            dict(meta, finetune={'enabled': True, 'updates_per_step': 2, 'critic_lr': 3e-4,
                                 'compile_update': True}))
  _fake_run(tmp_path / 'corrected', 's0', 'dqn_meta', 'train', {'train': [9]},
            dict(meta, residual={'enabled': True, 'scale': 0.5}))
  _fake_run(tmp_path / 'smaller', 's0', 'dqn_meta', 'train', {'train': [10]},
            dict(meta, residual={'enabled': True, 'scale': 0.25,
                                 'learner': {'actor_lr': 3e-4, 'hidden_sizes': [256, 256],
                                             'compile_update': True}}))
  groups = methods.collect([tmp_path / d for d in ('frozen', 'tuned', 'cut', 'fast', 'more',
                                                     'corrected', 'smaller')])
  assert sorted(m for m, _ in groups) == [
      'dqn_meta (trained on train)',
      'dqn_meta+finetune (trained on train)',
      'dqn_meta+finetune(critic_lr=0.0003,updates_per_step=2) (trained on train)',
      'dqn_meta+finetune(lr=0.0003) (trained on train)',
      'dqn_meta+interrupt5 (trained on train)',
      'dqn_meta+residual (trained on train)',
      'dqn_meta+residual(learner.actor_lr=0.0003,scale=0.25) (trained on train)']


def _eval_csv(run_dir, rows):
  (run_dir / 'eval.csv').write_text(
      'step,episodes,return_mean,return_std\n'
      + ''.join(f'{step},5,{ret},0.0\n' for step, ret in rows))


def test_env_steps_to_reach_reads_env_steps_and_pretraining(tmp_path, monkeypatch):
  monkeypatch.chdir(tmp_path)
  (tmp_path / 'checkpoints').mkdir()
  for name, steps in (('a', 1000), ('b', 2500)):
    (tmp_path / 'checkpoints' / f'{name}.json').write_text(json.dumps({'env_steps': steps}))
  meta = {'name': 'dqn_meta', 'steps_per_option': 10, 'interrupt_every': 0,
          'finetune': {'enabled': False},
          'option_paths': ['checkpoints/a.pt', 'checkpoints/b.pt']}
  _fake_run(tmp_path / 'sweep', 'm0', 'dqn_meta', 'train', {'train': [1]}, meta)
  _fake_run(tmp_path / 'sweep', 'm1', 'dqn_meta', 'train', {'train': [1]}, meta)
  _fake_run(tmp_path / 'sweep', 'd0', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  # eval.csv counts env steps for every agent, the meta-controller included.
  _eval_csv(tmp_path / 'sweep' / 'm0', [(1000, 50), (2000, 120), (3000, 90)])
  _eval_csv(tmp_path / 'sweep' / 'm1', [(1000, 10), (2000, 20), (3000, 110)])
  _eval_csv(tmp_path / 'sweep' / 'd0', [(1000, 10), (2000, 300)])
  run = tmp_path / 'sweep' / 'm0'
  assert run_files.env_steps_to_reach(plot.read_curve(run), 100) == 2000
  assert run_files.env_steps_to_reach(plot.read_curve(run), 121) is None
  assert run_files.pretraining_env_steps(run) == 3500
  assert run_files.pretraining_env_steps(tmp_path / 'sweep' / 'd0') == 0
  _fake_run(tmp_path / 'transfer', 'd1', 'ddpg', 'train', {'train': [1]},
            {'name': 'ddpg', 'warm_start': 'checkpoints/a.pt'})
  assert run_files.pretraining_env_steps(tmp_path / 'transfer' / 'd1') == 1000
  assert [m for m, _ in methods.collect(tmp_path / 'transfer')] == [
      'ddpg+transfer(a) (trained on train)']
  # The course baseline is the transfer arms' default source, named by '+transfer' alone.
  _fake_run(tmp_path / 'baseline', 'd2', 'ddpg', 'train', {'train': [1]},
            {'name': 'ddpg', 'warm_start': COURSE_BASELINE})
  assert [m for m, _ in methods.collect(tmp_path / 'baseline')] == [
      'ddpg+transfer (trained on train)']
  markdown = tables.steps_table(methods.collect(tmp_path / 'sweep'), [100, 115, 200])
  assert '| ddpg (trained on train) | 1 | 0 | 2,000 (1/1) | 2,000 (1/1) | 2,000 (1/1) |' in markdown
  # m1 never reaches 115 (it ends at 3,000 env steps): it is not dropped
  # from the median, which is then only bounded from below.
  assert ('| dqn_meta[a,b] (trained on train) | 2 | 3,500 | 2,500 (2/2) | beyond 2,500 (1/2) '
          '| beyond 3,000 (0/2) |') in markdown
  (tmp_path / 'checkpoints' / 'b.json').unlink()
  assert run_files.pretraining_env_steps(run) is None


def test_a_best_final_return_below_zero_gives_returns_but_no_fractions_of_it(tmp_path):
  _fake_run(tmp_path, 'd0', 'ddpg', 'train', {'train': [-5]}, {'name': 'ddpg'})
  _eval_csv(tmp_path / 'd0', [(50_000, 100), (100_000, -20)])
  table = tables.adaptation_table(methods.collect(tmp_path), [50_000], [0.5])
  assert table.startswith('Best final return: -20.0 (ddpg (trained on train)).')
  assert '| 50% of best (none: best <= 0) |' in table
  assert '| ddpg (trained on train) | 1 | 0 | 100.0 (1/1) | - |' in table


def test_counting_pretraining_moves_each_run_by_its_options_env_steps(tmp_path, monkeypatch):
  monkeypatch.chdir(tmp_path)
  (tmp_path / 'checkpoints').mkdir()
  (tmp_path / 'checkpoints' / 'a.json').write_text(json.dumps({'env_steps': 100_000}))
  meta = {'name': 'dqn_meta', 'steps_per_option': 10, 'interrupt_every': 0,
          'finetune': {'enabled': False}, 'option_paths': ['checkpoints/a.pt']}
  _fake_run(tmp_path / 'sweep', 'm0', 'dqn_meta', 'train', {'train': [1]}, meta)
  _fake_run(tmp_path / 'sweep', 'd0', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  _eval_csv(tmp_path / 'sweep' / 'm0', [(50_000, 800), (100_000, 900)])
  _eval_csv(tmp_path / 'sweep' / 'd0', [(50_000, 100), (150_000, 850), (200_000, 1000)])
  groups = methods.collect(tmp_path / 'sweep')
  own = tables.adaptation_table(groups, [100_000, 200_000], [0.5])
  total = tables.adaptation_table(groups, [100_000, 200_000], [0.5], count_pretraining=True)
  # Its own steps: the meta-controller is ahead at 100k; counted with its
  # 100k of pre-training, it starts at 150k and ends at 200k, where DDPG is ahead.
  assert '| dqn_meta[a] (trained on train) | 1 | 100,000 | 900.0 (1/1) | not trained' in own
  assert ('| dqn_meta[a] (trained on train) | 1 | 100,000 | first evaluation at 150,000 | '
          '900.0 (1/1) | 150,000 (1/1) |') in total
  assert '| ddpg (trained on train) | 1 | 0 | 475.0 (1/1) | 1000.0 (1/1) |' in total
  assert ('| dqn_meta[a] (trained on train) | 1 | 100,000 | 150,000 (1/1) |'
          in tables.steps_table(groups, [500], count_pretraining=True))
  (tmp_path / 'checkpoints' / 'a.json').unlink()
  with pytest.raises(ValueError, match="m0: its pre-training env steps are unknown"):
    tables.steps_table(groups, [500], count_pretraining=True)


def test_flips_table_gives_shares_of_flips_beside_their_base_rates(tmp_path):
  _fake_run(tmp_path / 'old', 'd0', 'ddpg', 'train', {'train': [1]})  # no flip counts
  for name, flips, near, at_switch in (('m0', 1.0, 0.5, 0.25), ('m1', 3.0, 1.5, 0.75)):
    _fake_run(tmp_path / 'new', name, 'dqn_meta', 'train', {'train': [1]})
    path = tmp_path / 'new' / name / 'eval_train.json'
    record = json.loads(path.read_text())
    record.update({'flips_mean': flips, 'flips_near_block_mean': near,
                   'near_block_fraction_mean': 0.2, 'flips_at_switch_mean': at_switch,
                   'switch_fraction_mean': 0.4, 'usage/run_mean': 0.75,
                   'usage/jump_mean': 0.25})
    path.write_text(json.dumps(record))
  markdown = tables.flips_table(methods.collect([tmp_path / 'old', tmp_path / 'new']))
  assert markdown.splitlines()[2:] == [
      '| dqn_meta (trained on train) | train | 2.00 | 0.50 [0.20] | 0.25 [0.40] | '
      'run 0.75, jump 0.25 |']
  assert tables.flips_table(methods.collect(tmp_path / 'old')) == ''
  assert tables.block_time_table(methods.collect(tmp_path / 'old')) == ''


def test_a_library_other_than_the_reports_names_its_method(tmp_path):
  meta = {'name': 'dqn_meta', 'steps_per_option': 10, 'interrupt_every': 0,
          'finetune': {'enabled': False}, 'option_paths': list(ROUGH_LIBRARY)}
  swapped = ['checkpoints/rough/run_rough_ss.pt'] + list(ROUGH_LIBRARY[1:])
  _fake_run(tmp_path / 'new', 's0', 'dqn_meta', 'train', {'train': [1, 2]}, meta)
  _fake_run(tmp_path / 'old', 's0', 'dqn_meta', 'train', {'train': [1, 2]},
            dict(meta, option_paths=['checkpoints/run.pt', 'checkpoints/jump_high.pt',
                                     'checkpoints/jump_far.pt']))  # before the move
  _fake_run(tmp_path / 'swapped', 's0', 'dqn_meta', 'train', {'train': [1, 2]},
            dict(meta, option_paths=swapped))
  _fake_run(tmp_path / 'subset', 's0', 'dqn_meta', 'train', {'train': [1, 2]},
            dict(meta, option_paths=['checkpoints/report/run.pt']))
  _fake_run(tmp_path / 'fall', 's0', 'dqn_meta', 'train', {'train': [1, 2]}, meta,
            task={'fall_ends_episode': True})
  _fake_run(tmp_path / 'flip', 's0', 'dqn_meta', 'train', {'train': [1, 2]}, meta,
            task={'flip_penalty': 100.0})
  _fake_run(tmp_path / 'td3', 's0', 'ddpg', 'train', {'train': [1, 2]},
            {'name': 'ddpg', 'twin_critics': True})
  _fake_run(tmp_path / 'long', 's0', 'dqn_meta', 'train', {'train': [1, 2]},
            dict(meta, option_paths=list(ROUGH_600K_LIBRARY)))
  groups = methods.collect([tmp_path / d for d in ('new', 'old', 'swapped', 'subset', 'fall',
                                                     'flip', 'td3', 'long')])
  assert sorted(m for m, _ in groups) == [
      'ddpg+td3 (trained on train)',
      'dqn_meta (trained on train)',
      'dqn_meta[rough] (trained on train)',
      'dqn_meta[rough]+fall_ends (trained on train)',
      'dqn_meta[rough]+flip_cost(100) (trained on train)',
      'dqn_meta[rough_600k] (trained on train)',
      'dqn_meta[run] (trained on train)',
      'dqn_meta[run_rough_ss,jump_far_rough,run_td3] (trained on train)']


def test_speedup_table_gives_the_env_steps_to_another_methods_early_return(tmp_path):
  _fake_run(tmp_path, 'm0', 'dqn_meta', 'train', {'train': [1]})
  _fake_run(tmp_path, 'm1', 'dqn_meta', 'train', {'train': [1]})
  _fake_run(tmp_path, 'd0', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  _fake_run(tmp_path, 'd1', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  _eval_csv(tmp_path / 'm0', [(50_000, 400), (100_000, 800)])
  _eval_csv(tmp_path / 'm1', [(50_000, 600), (100_000, 1000)])
  _eval_csv(tmp_path / 'd0', [(50_000, 100), (100_000, 450), (200_000, 1000)])
  _eval_csv(tmp_path / 'd1', [(50_000, 100), (100_000, 200), (200_000, 300)])
  lines = tables.speedup_table(methods.collect(tmp_path), 50_000).splitlines()[2:]
  # The meta-controller has 500 at 50k; one DDPG run reaches it at 200k, one
  # never within its 200k: the median is beyond 200k, not the one run's 200k.
  assert lines == [
      '| ddpg (trained on train) | 100.0 (2/2) | dqn_meta (trained on train) | 50,000 (2/2) | '
      '1.0x |',
      '| dqn_meta (trained on train) | 500.0 (2/2) | ddpg (trained on train) | '
      'beyond 200,000 (1/2) | > 4.0x |']


def test_adaptation_table_reads_returns_at_steps_and_fractions_of_the_best(tmp_path):
  _fake_run(tmp_path, 'm0', 'dqn_meta', 'train', {'train': [1]})
  _fake_run(tmp_path, 'm1', 'dqn_meta', 'train', {'train': [1]})
  _fake_run(tmp_path, 'd0', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  _eval_csv(tmp_path / 'm0', [(50_000, 400), (100_000, 800)])
  _eval_csv(tmp_path / 'm1', [(50_000, 600), (100_000, 1000)])
  _eval_csv(tmp_path / 'd0', [(50_000, 100), (100_000, 200), (200_000, 1000)])
  assert run_files.return_at(plot.read_curve(tmp_path / 'd0'), 150_000) == 600.0
  assert run_files.return_at(plot.read_curve(tmp_path / 'm0'), 200_000) is None
  markdown = tables.adaptation_table(methods.collect(tmp_path), [20_000, 50_000, 200_000],
                                        [0.5, 0.9])
  # Best final return: ddpg's 1000 (the meta-controller's runs end at 900).
  # m0 never reaches its 90% (900) within 100k env steps: the median of m1's
  # 100k and m0's "more than 100k" is only bounded from below.
  assert markdown.startswith('Best final return: 1000.0 (ddpg (trained on train)).')
  assert ('| ddpg (trained on train) | 1 | 0 | first evaluation at 50,000 | 100.0 (1/1) | '
          '1000.0 (1/1) | 200,000 (1/1) | 200,000 (1/1) |') in markdown
  assert ('| dqn_meta (trained on train) | 2 | 0 | first evaluation at 50,000 | 500.0 (2/2) | '
          'not trained that long | 75,000 (2/2) | beyond 100,000 (1/2) |') in markdown


def test_ablation_table_compares_each_method_with_the_reference(tmp_path):
  for name, agent, returns in (('r0', 'dqn_meta', [10, 30]), ('r1', 'dqn_meta', [20, 40]),
                               ('b0', 'ddpg', [40, 60])):
    _fake_run(tmp_path / 'sweep', name, agent, 'train', {'train': returns, 'shifted': returns})
    path = tmp_path / 'sweep' / name / 'eval_train.json'
    path.write_text(json.dumps(dict(json.loads(path.read_text()), flips_mean=len(name))))
  _fake_run(tmp_path / 'sweep', 'x0', 'ddpg', 'random', {'train': [0, 0]})  # other layout
  groups = methods.collect(tmp_path / 'sweep')
  markdown = tables.ablation_table(groups, 'dqn_meta (trained on train)',
                                      baseline='ddpg (trained on train)')
  rows = markdown.splitlines()[2:]
  assert rows == [
      '| ddpg (trained on train) | 1 | 50.0 +- 10.0 | 1.00x | 50.0 +- 10.0 | 2.00 | 0.50 | 1.0 '
      '| +25.0 | 1.00 [1.00, 1.00] |',
      '| dqn_meta (trained on train) | 2 | 25.0 +- 11.2 | 0.50x | 25.0 +- 11.2 | 2.00 | 0.50 '
      '| 1.0 | reference |  |']
  with pytest.raises(ValueError, match="ablation reference 'nope'"):
    tables.ablation_table(groups, 'nope')
  with pytest.raises(ValueError, match="baseline 'nope'"):
    tables.ablation_table(groups, 'dqn_meta (trained on train)', baseline='nope')


def test_terrain_runs_fill_the_same_tables_under_the_courses_metric_names(tmp_path):
  run_dir = tmp_path / 'h0'
  run_dir.mkdir()
  (run_dir / 'run.json').write_text(json.dumps({'agent': 'ddpg', 'layout': 'train'}))
  (run_dir / 'eval_train.json').write_text(json.dumps(
      {'returns': [1.0, 3.0], 'distance_mean': 10.0, 'features_cleared_mean': 4.0,
       'stuck_mean': 0.25, 'upside_down_mean': 0.5, 'flips_mean': 2.0,
       'flips_near_feature_mean': 1.0, 'near_feature_fraction_mean': 0.3,
       'time_before_feature_mean': 3.0, 'time_on_feature_mean': 1.0}))
  groups = methods.collect(tmp_path)
  markdown, rows = tables.table(groups)
  row = rows[('ddpg (trained on train)', 'train')]
  assert row['blocks_cleared_mean'] == 4.0 and row['stuck_on_block_mean'] == 0.25
  assert '| 10.0 | 4.0 | 0.25 | 0.50 |' in markdown
  assert '| ddpg (trained on train) | train | 2.00 | 0.50 [0.30] | - | - |' in (
      tables.flips_table(groups))
  # 4 s before and on features for 4 features cleared.
  assert tables.block_time_table(groups).splitlines()[2:] == [
      '| ddpg (trained on train) | train | 1 | 3.0 | 1.0 | 4.0 | 1.00 |']


def test_summary_table_compares_each_method_with_the_baseline_of_its_layout(tmp_path):
  _fake_run(tmp_path, 'b0', 'ddpg', 'train', {'train': [40, 60], 'shifted': [20, 20]})
  _fake_run(tmp_path, 'r0', 'ddpg', 'random', {'train': [10, 10]})
  _fake_run(tmp_path, 'm0', 'dqn_meta', 'random', {'train': [20, 20], 'train@1': [5, 5]})
  _fake_run(tmp_path, 'm1', 'dqn_meta', 'train', {'train': [25, 25], 'shifted': [30, 30]})
  groups = methods.collect(tmp_path)
  rows = tables.summary_table(
      groups, ['ddpg (trained on train)', 'ddpg (trained on random)']).splitlines()
  assert len(rows[0].split('|')) == len(rows[1].split('|'))
  assert rows[2:] == [
      '| ddpg (trained on random) | 1 | 10.0 +- 0.0 |  |  |  | 10.0 [10.0, 10.0] | '
      'ddpg (trained on random) | 1.00x |  |  |  |  | 0.50 |',
      '| ddpg (trained on train) | 1 | 50.0 +- 10.0 | 20.0 +- 0.0 |  |  | 50.0 [50.0, 50.0] | '
      'ddpg (trained on train) | 1.00x | 1.00x |  |  |  | 0.50 |',
      '| dqn_meta (trained on random) | 1 | 20.0 +- 0.0 |  | 5.0 +- 0.0 |  | 20.0 [20.0, 20.0] | '
      'ddpg (trained on random) | 2.00x |  | 1.00 [1.00, 1.00] |  |  | 0.50 |',
      '| dqn_meta (trained on train) | 1 | 25.0 +- 0.0 | 30.0 +- 0.0 |  |  | 25.0 [25.0, 25.0] | '
      'ddpg (trained on train) | 0.50x | 1.50x | 0.00 [0.00, 0.00] |  |  | 0.50 |']
  assert 'none' in tables.summary_table(groups, ['ddpg (trained on train)'])
  with pytest.raises(ValueError, match="summary baseline 'nope'"):
    tables.summary_table(groups, ['nope'])


def test_summary_table_gives_flips_with_an_interval_and_against_the_baseline(tmp_path):
  for name, agent, flips in (('b0', 'ddpg', 0.2), ('b1', 'ddpg', 0.4),
                             ('m0', 'dqn_meta', 0.1), ('m1', 'dqn_meta', 0.3)):
    _fake_run(tmp_path, name, agent, 'train', {'train': [1, 1]})
    path = tmp_path / name / 'eval_train.json'
    path.write_text(json.dumps(dict(json.loads(path.read_text()), flips_mean=flips)))
  rows = tables.summary_table(methods.collect(tmp_path), ['ddpg (trained on train)'])
  baseline_row, meta_row = rows.splitlines()[2:]
  assert baseline_row.endswith('| 0.30 [0.20, 0.40] |  | 0.50 |')
  # Of the 4 (baseline, meta) pairs, the meta run flips less in 3: 0.1 < 0.2, 0.4 and 0.3 < 0.4.
  assert '| 0.20 [0.10, 0.30] | 0.75 [' in meta_row


def test_median_bounds_place_unreached_runs_between_their_last_step_and_infinity():
  last = [200_000] * 3
  # Every run that matters for the median reached it: the bounds meet.
  assert tables.median_bounds([150_000, None, 140_000], last) == (150_000, 150_000)
  assert tables.median_bounds([100_000, 200_000], last[:2]) == (150_000, 150_000)
  # One of two middle runs never reached it: only a low bound.
  assert tables.median_bounds([60_000, None], last[:2]) == (130_000, float('inf'))
  # A run that stopped unreached at 60k may yet have taken less than the others.
  assert tables.median_bounds([100_000, 150_000, None], [200_000, 200_000, 60_000]) == (
      100_000, 150_000)


def test_targets_table_counts_unreached_runs_and_shares_of_the_train_return(tmp_path):
  for terrain, scratch_rows in (('hurdles', [[(50_000, 0), (150_000, 600), (200_000, 900)],
                                             [(50_000, 0), (200_000, 100)],
                                             [(50_000, 0), (100_000, 500), (200_000, 900)]]),
                                ('gaps', [[(50_000, 0), (100_000, 550), (200_000, 900)]])):
    sweep = tmp_path / terrain
    _fake_run(sweep, 'm0', 'dqn_meta', 'train',
              {'train': [100, 100], 'shifted': [95, 95], 'train@1': [80, 80], 'train@2': [90, 100]})
    _eval_csv(sweep / 'm0', [(10_000, 400), (50_000, 500), (200_000, 600)])
    for i, rows in enumerate(scratch_rows):
      _fake_run(sweep, f'd{i}', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
      _eval_csv(sweep / f'd{i}', rows)
  lines = tables.targets_table([tmp_path / 'hurdles', tmp_path / 'gaps'],
                                  'ddpg (trained on train)', 50_000).splitlines()
  assert len(lines) == 4
  # Hurdles: 500 at 50k; the from-scratch runs reach it at 100k, 150k and
  # never: the median is 150k, 3.0x. Gaps: 100k, 2.0x.
  assert lines[2] == ('| hurdles | dqn_meta (trained on train) | 1 | 500.0 (1/1) | 150,000 (2/3) | '
                      '3.0x | yes | 100.0 | 95.0 (95%) | 80.0 (80%) | 95.0 (95%) | no |')
  assert lines[3] == ('| gaps | dqn_meta (trained on train) | 1 | 500.0 (1/1) | 100,000 (1/1) | '
                      '2.0x | no | 100.0 | 95.0 (95%) | 80.0 (80%) | 95.0 (95%) | no |')
  with pytest.raises(ValueError, match="no finished runs of 'td3'"):
    tables.targets_table([tmp_path / 'gaps'], 'td3', 50_000)


def test_targets_table_says_beyond_or_between_when_runs_never_reach_the_return(tmp_path):
  sweeps = {'beyond': [[(50_000, 0), (100_000, 600)], [(50_000, 0), (120_000, 100)]],
            'between': [[(50_000, 0), (100_000, 600)], [(50_000, 0), (200_000, 600)],
                        [(50_000, 0), (60_000, 100)]],
            'settled': [[(50_000, 0), (160_000, 600)], [(50_000, 0), (170_000, 100)]]}
  for name, runs in sweeps.items():
    sweep = tmp_path / name
    _fake_run(sweep, 'm0', 'dqn_meta', 'train', {'train': [0]})
    _eval_csv(sweep / 'm0', [(50_000, 500)])
    for i, rows in enumerate(runs):
      _fake_run(sweep, f'd{i}', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
      _eval_csv(sweep / f'd{i}', rows)
  rows = tables.targets_table([tmp_path / n for n in sweeps], 'ddpg (trained on train)',
                                 50_000).splitlines()[2:]
  # 100k and more than 120k: beyond 110k, 2.2x so far, under 3x or not.
  assert '| beyond 110,000 (1/2) | > 2.2x | not yet known | 0.0 | - | - | - | - |' in rows[0]
  # 100k, 200k and a run that stopped unreached at 60k: the median is 100k-200k.
  assert '| 100,000-200,000 (2/3) | 2.0-4.0x | not yet known |' in rows[1]
  # 160k and more than 170k: beyond 165k, so 3x is passed whatever comes.
  assert '| beyond 165,000 (1/2) | > 3.3x | yes |' in rows[2]


def test_targets_table_names_the_methods_it_leaves_out(tmp_path, capsys):
  _fake_run(tmp_path, 'm0', 'dqn_meta', 'train', {'train': [1]})
  _eval_csv(tmp_path / 'm0', [(60_000, 500)])
  _fake_run(tmp_path, 'd0', 'ddpg', 'train', {'train': [1]}, {'name': 'ddpg'})
  _eval_csv(tmp_path / 'd0', [(50_000, 0)])
  assert len(tables.targets_table([tmp_path], 'ddpg (trained on train)',
                                     50_000).splitlines()) == 2
  assert 'dqn_meta (trained on train) left out of the targets' in capsys.readouterr().err


def test_a_method_is_described_by_data_and_named_from_it(tmp_path):
  _fake_run(tmp_path / 's', 'a', 'dqn_meta', 'train', {'train': [1.0, 2.0]},
            agent_config={'option_paths': list(ROUGH_600K_LIBRARY), 'meta_policy': 'uniform',
                          'finetune': {'enabled': True}})
  _fake_run(tmp_path / 's', 'b', 'dqn_meta', 'train', {'train': [1.0, 2.0]},
            agent_config={'option_paths': [ROUGH_600K_LIBRARY[0]] * 2})
  found = {m for m, _ in methods.collect(tmp_path / 's')}
  (uniform,) = [m for m in found if 'uniform' in m.variant]
  (copies,) = [m for m in found if m is not uniform]
  assert (uniform.agent, uniform.library, uniform.variant, uniform.layout) == (
      'dqn_meta', 'rough_600k', '+finetune+uniform', 'train')
  assert uniform == 'dqn_meta[rough_600k]+finetune+uniform (trained on train)'
  assert copies == 'dqn_meta[run_rough_600k,run_rough_600k] (trained on train)'
  assert methods.find([uniform, copies], str(copies), 'reference') is copies
  with pytest.raises(ValueError, match=r"reference 'x': no such method evaluated on train"):
    methods.find([uniform], 'x', 'reference')


def test_by_arm_keeps_arms_apart_that_no_switch_names(tmp_path):
  # Two arms of one agent and config, one trained longer: by method they
  # pool into one row; by arm they are two, named by their arms.
  for arm, returns in (('scratch', [1.0, 2.0]), ('equal_steps', [5.0, 7.0])):
    _fake_run(tmp_path / 's', f'arm={arm}-seed=0', 'ddpg', 'train', {'train': returns},
              agent_config={'twin_critics': True})
    spec = tmp_path / 's' / f'arm={arm}-seed=0' / 'run.json'
    spec.write_text(json.dumps(dict(json.loads(spec.read_text()), arm=arm)))
  assert [m for m, _ in methods.collect(tmp_path / 's')] == ['ddpg+td3 (trained on train)']
  by_arm = methods.collect(tmp_path / 's', by_arm=True)
  assert sorted(m for m, _ in by_arm) == ['equal_steps (trained on train)',
                                          'scratch (trained on train)']
  (longer,) = [m for m, _ in by_arm if m.startswith('equal_steps')]
  assert (longer.agent, longer.variant, longer.layout) == ('ddpg', '+td3', 'train')
  _, rows = tables.table(by_arm)
  assert rows[('equal_steps (trained on train)', 'train')]['return_mean'] == 6.0


def test_option_usage_by_feature_kind_is_each_options_share_there(tmp_path):
  for name, (hurdle_a, hurdle_b, gap_a) in {'m0': (30, 10, 5), 'm1': (10, 30, 15)}.items():
    _fake_run(tmp_path, name, 'dqn_meta', 'train', {'train': [1.0]})
    path = tmp_path / name / 'eval_train.json'
    path.write_text(json.dumps(dict(
        json.loads(path.read_text()), **{
            'steps_at/hurdle/a_mean': hurdle_a, 'steps_at/hurdle/b_mean': hurdle_b,
            'steps_at/gap/a_mean': gap_a, 'steps_at/gap/b_mean': 0.0,
            'steps_at/stairs/a_mean': 0.0, 'steps_at/stairs/b_mean': 0.0})))
  _fake_run(tmp_path, 'd0', 'ddpg', 'train', {'train': [1.0]})
  groups = methods.collect(tmp_path)
  usage = tables.usage_by_kind(groups[('dqn_meta (trained on train)', 'train')])
  assert usage == {'hurdle': (40.0, {'a': 0.5, 'b': 0.5}), 'gap': (10.0, {'a': 1.0, 'b': 0.0})}
  assert tables.usage_by_kind(groups[('ddpg (trained on train)', 'train')]) == {}
  markdown = tables.kind_usage_table(groups)
  assert '| dqn_meta (trained on train) | train | hurdle | 40.0 | a 0.50, b 0.50 |' in markdown
  assert 'stairs' not in markdown and 'ddpg' not in markdown  # never there, not counted
  from hier_composer.launch.results import figures  # pylint: disable=g-import-not-at-top
  assert figures.kind_usage(groups, tmp_path / 'usage.png')
  assert (tmp_path / 'usage.png').stat().st_size > 1000
  assert not figures.kind_usage(groups, tmp_path / 'none.png', layout='shifted')
  assert not (tmp_path / 'none.png').exists()
