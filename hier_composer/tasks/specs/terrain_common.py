"""What the terrain benchmark's tasks share (tasks/terrain.py): one
observable of the features ahead, a dense or sparse reward, a window of
compiled box geoms."""

from hier_composer import validation as v
from hier_composer.tasks import terrain
from hier_composer.tasks.spec import COMMON
from hier_composer.tasks.spec import COMMON_RULES
from hier_composer.tasks.spec import COURSE
from hier_composer.tasks.spec import LAYOUT_RULES

MIN_GEOM_WINDOW = 16

DEFAULTS = dict(
    COMMON,
    layout='train',
    train_layout_seed=0,
    **COURSE,
    features_ahead=2,         # features described in `terrain_ahead`
    reward='dense',           # 'dense': v_x - 0.1|u|^2; 'sparse': +1 per feature
    # Box geoms compiled (the features', or the platforms' on `gaps`), moved
    # along with the cheetah (arenas/blocks.py): fewer bodies make MuJoCo's
    # step faster. At least MIN_GEOM_WINDOW, so that the boxes ahead always
    # reach past what the cheetah can meet within a control step.
    geom_window=48,
)
RULES = dict(
    COMMON_RULES,
    **LAYOUT_RULES,
    features_ahead=v.POSITIVE_INT,
    reward=v.one_of(*terrain.REWARDS),
    geom_window=v.Rule(f'an integer >= {MIN_GEOM_WINDOW}',
                       lambda n: isinstance(n, int) and not isinstance(n, bool)
                       and n >= MIN_GEOM_WINDOW),
)


def terrain_task(walker, arena, settings, common):
  """A `TerrainCourse` over `arena`."""
  return terrain.TerrainCourse(
      walker, arena, features_ahead=settings['features_ahead'], reward=settings['reward'],
      pit_ends_episode=settings.get('pit_ends_episode', False),
      pit_penalty=settings.get('pit_penalty', 0.0), **common,
      **{k: settings[k] for k in COURSE})
