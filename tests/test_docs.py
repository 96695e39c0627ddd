"""The docs quote generated tables through docs/splice_tables.py markers."""

import glob
import importlib.util
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_SPEC = importlib.util.spec_from_file_location(
    'splice_tables', os.path.join(ROOT, 'docs', 'splice_tables.py'))
splice_tables = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(splice_tables)

SOURCE = '''# Generated

| a | b |
|---|---|
| 1 | 2 |

Best final return: 7.0 (x).

| c |
|---|
| 3 |
| 4 |
'''


def _read(path):
  if path != 'gen.md':
    raise FileNotFoundError(path)
  return SOURCE


def test_splice_replaces_each_marked_block_and_nothing_else():
  text = ('prose\n'
          '<!-- generated: gen.md, table 2 -->\n| c |\n|---|\n| old |\n\nmore prose\n'
          '<!-- generated: gen.md, line "Best final return:" -->\nBest final return: 1.0 (y).\n'
          '| untouched |\n')
  assert splice_tables.splice(text, _read) == (
      'prose\n'
      '<!-- generated: gen.md, table 2 -->\n| c |\n|---|\n| 3 |\n| 4 |\n\nmore prose\n'
      '<!-- generated: gen.md, line "Best final return:" -->\nBest final return: 7.0 (x).\n'
      '| untouched |\n')


def test_splice_fills_a_marker_with_nothing_under_it():
  text = '<!-- generated: gen.md, table 1 -->\n\nafter\n'
  assert splice_tables.splice(text, _read) == (
      '<!-- generated: gen.md, table 1 -->\n| a | b |\n|---|---|\n| 1 | 2 |\n\nafter\n')
  # Text right under a marker stays, after a blank line, and is never taken for the block.
  text = ('<!-- generated: gen.md, table 1 -->\nprose\n'
          '<!-- generated: gen.md, line "Best final return:" -->\nprose\n')
  once = splice_tables.splice(text, _read)
  assert once == (
      '<!-- generated: gen.md, table 1 -->\n| a | b |\n|---|---|\n| 1 | 2 |\n\nprose\n'
      '<!-- generated: gen.md, line "Best final return:" -->\nBest final return: 7.0 (x).\n'
      'prose\n')
  assert splice_tables.splice(once, _read) == once


def test_splice_refuses_a_new_header_unless_asked_and_leaves_code_fences_alone():
  text = '<!-- generated: gen.md, table 1 -->\n| x | y |\n|---|---|\n'
  with pytest.raises(splice_tables.SpliceError, match="header '| a | b |', not '| x | y |'"):
    splice_tables.splice(text, _read)
  assert splice_tables.splice(text, _read, new_headers=True).startswith(
      '<!-- generated: gen.md, table 1 -->\n| a | b |')
  # A header's figures follow the data.
  best = lambda value: f'| method | 50% of best ({value}) |\n|---|---|\n'
  assert splice_tables.splice('<!-- generated: gen.md, table 1 -->\n' + best('1,761'),
                              lambda path: best('1,777.5')) == (
      '<!-- generated: gen.md, table 1 -->\n' + best('1,777.5'))
  fenced = '```\n<!-- generated: gen.md, table 1 -->\n```\n'
  assert splice_tables.splice(fenced, _read) == fenced


@pytest.mark.parametrize('marker, message', [
    ('<!-- generated: gen.md, table 3 -->', 'gen.md has 2 tables, not a table 3'),
    ('<!-- generated: other.md, table 1 -->', 'other.md: no such file'),
    ('<!-- generated: gen.md, line "Worst:" -->', "no line starting with 'Worst:'"),
])
def test_splice_names_a_bad_marker(marker, message):
  with pytest.raises(splice_tables.SpliceError, match=message):
    splice_tables.splice(f'x\n{marker}\n', _read)


def _quoting_docs():
  """Every hand-written page that may quote generated tables: the experiment
  pages, the guide and the README (a page without markers passes as it is)."""
  pages = [os.path.join(ROOT, 'README.md')]
  for folder in ('experiments', 'guide'):
    pages += glob.glob(os.path.join(ROOT, 'docs', folder, '**', '*.md'), recursive=True)
  return sorted(pages)


def test_the_docs_quote_their_sources_as_they_are():
  docs = _quoting_docs()
  assert any(os.sep + 'experiments' + os.sep in page for page in docs)
  assert splice_tables.main(['--check'] + docs) == 0
