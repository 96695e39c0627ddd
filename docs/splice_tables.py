r"""Copies generated tables into the hand-written docs, so they never drift.

`launch/aggregate.py` writes its tables to files of their own (e.g.
docs/experiments/composable_library/rough_library.md); the experiment pages
(docs/experiments/<name>/README.md) and the README quote some of them
beside their prose. Each quoted block follows a marker naming its source:

    <!-- generated: docs/experiments/composable_library/rough_library.md, table 3 -->
    | method | ... |            (the source's 3rd table, replaced as a whole)

    <!-- generated: docs/experiments/composable_library/rough_library.md, line "Best final return:" -->
    Best final return: ...     (the source's first line with that prefix)

    python docs/splice_tables.py README.md docs/experiments/*/README.md          # rewrite
    python docs/splice_tables.py --check README.md docs/experiments/*/README.md  # exit 1 if stale

Paths in markers are relative to the repository root. The quoted block
sits directly under its marker: a table marker replaces the table there
(or inserts one), a line marker the line there when it starts with the
prefix (or inserts one). Markers inside code fences are text. A marker
whose source, table or line does not exist is an error, and so is a table
whose header row would change other than in its numbers (the source's
tables were renumbered, or its columns changed: check the marker, then pass
--new_headers); the files are
then left as they were (each is written atomically, only once every marker
of every file resolved).
"""

import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARKER = re.compile(r'^<!-- generated: (?P<source>\S+), '
                    r'(?:table (?P<table>\d+)|line "(?P<prefix>[^"]+)") -->$')


class SpliceError(ValueError):
  """A marker that names a missing source, table or line."""


def _columns(header):
  """A header row with its numbers blanked: headers may quote figures of the
  data (e.g. '50% of best (1761)'), which change with it."""
  return re.sub(r'\d[\d,.]*', '#', header)


def tables(lines):
  """The markdown tables of `lines`: lists of consecutive lines starting with '|'."""
  found, current = [], []
  for line in lines + ['']:
    if line.startswith('|'):
      current.append(line)
    elif current:
      found.append(current)
      current = []
  return found


def _quoted_block(source_lines, match, where):
  """The lines a marker quotes, read from its source."""
  if match['table'] is not None:
    number = int(match['table'])
    source_tables = tables(source_lines)
    if not 1 <= number <= len(source_tables):
      raise SpliceError(f'{where}: {match["source"]} has {len(source_tables)} tables, '
                        f'not a table {number}')
    return source_tables[number - 1]
  for line in source_lines:
    if line.startswith(match['prefix']):
      return [line]
  raise SpliceError(f'{where}: {match["source"]} has no line starting with {match["prefix"]!r}')


def splice(text, read_source, new_headers=False):
  """`text` with the block under each marker replaced by its source's.

  `read_source(path)` returns a source's text. The replaced block is the
  table directly under a `table N` marker, or the line directly under a
  `line "..."` marker if it starts with the prefix; where there is none,
  the source's block is inserted (with a blank line before any text that
  follows). A table's header row may change only with `new_headers`.
  """
  lines = text.split('\n')
  out, i, in_fence = [], 0, False
  while i < len(lines):
    line = lines[i]
    out.append(line)
    i += 1
    if line.lstrip().startswith('```'):
      in_fence = not in_fence
    match = None if in_fence else MARKER.match(line)
    if not match:
      continue
    where = f'line {i}'
    try:
      source_text = read_source(match['source'])
    except FileNotFoundError:
      raise SpliceError(f'{where}: marker source {match["source"]}: no such file') from None
    block = _quoted_block(source_text.split('\n'), match, where)
    if match['table'] is not None:
      old = []
      while i < len(lines) and lines[i].startswith('|'):
        old.append(lines[i])
        i += 1
      if old and _columns(old[0]) != _columns(block[0]) and not new_headers:
        raise SpliceError(f'{where}: {match["source"]} table {match["table"]} has the header '
                          f'{block[0]!r}, not {old[0]!r}: check the marker, then pass '
                          '--new_headers')
    elif i < len(lines) and lines[i].startswith(match['prefix']):
      i += 1
    out.extend(block)
    if match['table'] is not None and i < len(lines) and lines[i].strip():
      out.append('')
  return '\n'.join(out)


def _read_from_root(path):
  with open(os.path.join(ROOT, path), encoding='utf-8') as f:
    return f.read()


def main(argv=None):
  parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
  parser.add_argument('--check', action='store_true',
                      help='only report the files whose quoted blocks are stale')
  parser.add_argument('--new_headers', action='store_true',
                      help='let quoted tables take their sources\' new header rows')
  parser.add_argument('files', nargs='+')
  args = parser.parse_args(argv)
  new_texts, stale = {}, []
  for path in args.files:
    with open(path, encoding='utf-8') as f:
      text = f.read()
    try:
      new_texts[path] = splice(text, _read_from_root, args.new_headers)
    except SpliceError as e:
      sys.exit(f'{path}: {e}')
    if new_texts[path] != text:
      stale.append(path)
  if args.check:
    for path in stale:
      print(f'{path}: quoted tables differ from their sources; '
            f'run python docs/splice_tables.py {path}')
    return 1 if stale else 0
  for path in stale:
    tmp = path + '.tmp'
    with open(tmp, 'w', encoding='utf-8') as f:
      f.write(new_texts[path])
    os.replace(tmp, path)
    print(f'{path}: updated')
  return 0


if __name__ == '__main__':
  sys.exit(main())
