"""Experiment specs: which variants, trajectories, seeds and episodes to run.

A spec is a YAML file::

    name: publish
    episodes: 400              # per run; the paper: 1500
    seeds: [0, 1, 2]
    trajectories: [RT1, RT2]
    baseline: ddpg             # the variant IR_n is measured against
    checkpoint_every: 10       # episodes between checkpoints (model + replay buffer)
    eval_every: 10             # episodes between deterministic evaluations
    eval_episodes: 3           # fixed starts per evaluation
    eval_seed: null            # null: RT1's paper start, then seeds 10000, 10001, ...; an integer S:
                               # reset(seed=S + i), the starts of `python -m sb3_mpqdpg.evaluate --seed S`
    snapshot_every: 0          # episodes between policy snapshots (weights only) kept in snapshots/; 0: none
    env_kwargs: {}             # passed to gym.make (e.g. episode_steps for quick tests)
    variants:
      ddpg:      {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
      mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}}
      mpqdpg-n2-random:
        {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random}, trajectories: [RT1]}
      mpqdpg-n2-scaled: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, reward_scale: 0.01}

``trajectories`` are ``RT1``, ``RT2`` and ours, ``Random`` (``RemusTracking-Random-v0``: a new reference
drawn at every reset). A variant may set ``eval_trajectories`` (e.g. ``[RT1, RT2]``): its runs are also
evaluated there, on the same starts and env options, into ``eval_RT1.csv`` and so on (a generalist's
evaluations on trajectories it has not seen).

A variant may also set ``seeds``, ``trajectories``, ``episodes`` (a variant whose curve needs longer
to flatten; the report's windows are per row, so its R_av is over the last two-thirds of its own
episodes; a mapping such as ``{RT1: 1500, RT2: 2000}`` gives each trajectory's row its own),
``env_kwargs`` (merged over the spec's), ``init_from`` (a saved model, repository-relative, ``{env_id}`` and
``{trajectory}`` filled in per row, whose weights the run starts from: fine-tuning a published agent),
``critic_warmup`` (env steps after ``learning_starts`` during which the actor's weights are held and only the
critics and target networks learn: a fine-tuned critic re-learns its values before the actor follows it, or a
residual policy's critics learn the controller's values before its correction moves; every algorithm),
``scenario`` (the env options of one of the robustness scenarios, :data:`envs.scenarios.SCENARIOS`, e.g.
``combined``: a robust agent trained under them; between the spec's ``env_kwargs`` and the variant's; with the
env option ``disturbance_probability: p`` a run trains on a mixture, a share ``1 - p`` of its episodes in still
water, and is evaluated under the disturbances on every start) and
``reward_scale``: the rewards the algorithm learns from are multiplied by it, while every reported total reward stays in the paper's units (the
scaling wraps the env outside SB3's ``Monitor``).

A spec may instead name another with ``extends: publish.yml`` (a path from its own folder) and give
only what differs: its keys replace the other's, whole (``variants`` included). With the same
``name`` (inherited unless given) it runs into the same folders, so ``extends`` plus a larger
``episodes`` carries every run of a finished spec further while the first spec's report still reads
its own episodes. ``Spec.upto(E)`` (``report --episodes E``) reads every row to at most E episodes instead.

``extra_seeds`` adds seeds to single rows, each named ``<trajectory>/<variant>``::

    extra_seeds: {RT2/ddpg: [3]}   # RT2's DDPG row runs seed 3 besides the spec's seeds

so an extending spec can give a row a seed in place of one that cannot go on, without restating the
variants (nor adding the seed to the variant's other trajectory).

Hyper-parameters come from the zoo config named by ``conf`` (relative paths are taken from the
repository root, then from the spec's folder); ``hyperparams`` holds only what makes the variant
(n, the critic selection rule), nothing copied.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from sb3_mpqdpg.algorithms import ALGORITHM_NAMES
from sb3_mpqdpg.common.validation import is_count

REPO_ROOT = Path(__file__).resolve().parents[2]
ALGOS = ALGORITHM_NAMES
#: what a run trains on (``RemusTracking-<trajectory>-v0``): the paper's two references, or ours, a new
#: reference drawn at every reset (``trajectory="random"``)
TRAJECTORIES = ("RT1", "RT2", "Random")


def repo_relative(path: str | Path) -> str:
    """``path`` as the repository names it: relative to its root where it lies inside, else as given."""
    resolved = Path(path).resolve()
    return (resolved.relative_to(REPO_ROOT) if resolved.is_relative_to(REPO_ROOT) else Path(path)).as_posix()


@dataclass(frozen=True)
class RunConfig:
    """One training run: a variant on a trajectory with a seed."""

    spec_name: str
    variant: str
    algo: str
    conf: str
    hyperparams: dict[str, Any]
    trajectory: str
    seed: int
    episodes: int
    checkpoint_every: int
    eval_every: int
    eval_episodes: int
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    reward_scale: float = 1.0
    snapshot_every: int = 0
    eval_seed: int | None = None
    #: trajectories the run is also evaluated on, besides its own (``eval_<trajectory>.csv``): a generalist's
    eval_trajectories: tuple[str, ...] = ()
    #: a saved model (repository-relative path) whose weights the run starts from instead of random ones
    init_from: str | None = None
    #: env steps after ``learning_starts`` during which only the critics (and target networks) learn: the
    #: actor's weights are held, so that a fine-tuned critic re-learns its values before the actor follows it
    critic_warmup: int = 0

    @property
    def env_id(self) -> str:
        return f"RemusTracking-{self.trajectory}-v0"

    @property
    def name(self) -> str:
        """``<trajectory>/<variant>/seed_<k>``: the run's folder under OUT, and what ``--only`` matches."""
        return f"{self.trajectory}/{self.variant}/seed_{self.seed}"

    def folder(self, out: Path) -> Path:
        return Path(out) / self.name


@dataclass
class Spec:
    name: str
    episodes: int
    seeds: list[int]
    trajectories: list[str]
    variants: dict[str, dict[str, Any]]
    baseline: str | None = None
    checkpoint_every: int = 10
    eval_every: int = 10
    eval_episodes: int = 3
    snapshot_every: int = 0
    eval_seed: int | None = None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    extra_seeds: dict[str, list[int]] = field(default_factory=dict)  # "<trajectory>/<variant>": seeds added to that row
    report_episodes: list[int] = field(default_factory=list)  # budgets make results also reports the spec at
    path: Path | None = None

    def rows(self) -> dict[str, list[int]]:
        """``<trajectory>/<variant>`` of each row, with the seeds its variant gives it (``extra_seeds`` aside)."""
        return {f"{t}/{variant}": list(v.get("seeds", self.seeds))
                for variant, v in self.variants.items() for t in v.get("trajectories", self.trajectories)}  # fmt: skip

    def runs(self) -> list[RunConfig]:
        out = []
        for row, seeds in self.rows().items():
            trajectory, variant = row.split("/", 1)
            v = self.variants[variant]
            for seed in [*seeds, *self.extra_seeds.get(row, [])]:
                out.append(RunConfig(self.name, variant, v["algo"], self._conf(v["conf"]), dict(v.get("hyperparams", {})),
                                     trajectory, int(seed), self.row_episodes(variant, trajectory), self.checkpoint_every, self.eval_every,
                                     self.eval_episodes, self.variant_env_kwargs(variant),
                                     float(v.get("reward_scale", 1.0)), self.snapshot_every, self.eval_seed,
                                     tuple(v.get("eval_trajectories", ())), self.init_from(variant, trajectory),
                                     int(v.get("critic_warmup", 0))))  # fmt: skip
        return out

    def init_from(self, variant: str, trajectory: str) -> str | None:
        """A variant's ``init_from`` for one trajectory (``{env_id}`` and ``{trajectory}`` filled in), or None."""
        template = self.variants[variant].get("init_from")
        if template is None:
            return None
        return str(template).format(trajectory=trajectory, env_id=f"RemusTracking-{trajectory}-v0")

    def variant_env_kwargs(self, variant: str) -> dict[str, Any]:
        """A variant's env options: the spec's, then its ``scenario``'s, then its own ``env_kwargs``."""
        from envs.scenarios import scenario_kwargs

        v = self.variants[variant]
        scenario = scenario_kwargs(v["scenario"]) if "scenario" in v else {}
        return {**self.env_kwargs, **scenario, **v.get("env_kwargs", {})}

    def row_episodes(self, variant: str, trajectory: str) -> int:
        """The episodes of a row: its variant's ``episodes`` (a number, or one per trajectory), else the spec's."""
        episodes = self.variants[variant].get("episodes", self.episodes)
        return int(episodes.get(trajectory, self.episodes) if isinstance(episodes, dict) else episodes)

    def upto(self, episodes: int) -> Spec:
        """This spec read to at most ``episodes`` a row (``report --episodes``): every row's budget capped,
        so the report reads each run to there, as a spec of that length would."""
        if not is_count(episodes, 1):
            raise ValueError(f"episodes must be an integer >= 1, got {episodes!r}")

        def cap(value):
            return {t: min(e, episodes) for t, e in value.items()} if isinstance(value, dict) else min(value, episodes)

        variants = {
            name: {**v, **({"episodes": cap(v["episodes"])} if "episodes" in v else {})} for name, v in self.variants.items()
        }
        return replace(self, episodes=min(self.episodes, episodes), variants=variants)

    def _conf(self, conf: str) -> str:
        for base in (REPO_ROOT, self.path.parent if self.path else REPO_ROOT):
            if (base / conf).exists():
                return str((base / conf).resolve())
        if Path(conf).exists():
            return str(Path(conf).resolve())
        raise ValueError(f"spec {self.name!r}: no zoo config {conf!r}")


def _read(path: Path, chain: list[Path]) -> dict[str, Any]:
    """The spec file's keys, over those of the spec it ``extends`` (and so on down the chain)."""
    raw = yaml.safe_load(path.read_text()) or {}
    if not isinstance(raw, dict):
        raise ValueError(f"spec {path}: not a mapping of keys")
    if "extends" not in raw:
        return raw
    base = path.parent / str(raw.pop("extends"))
    if not base.exists():
        raise ValueError(f"spec {path}: extends {base}, which does not exist")
    if base.resolve() in [*chain, path.resolve()]:
        raise ValueError(f"spec {path}: extends {base}, which extends it back")
    return {**_read(base, [*chain, path.resolve()]), **raw}


def load_spec(path: str | Path) -> Spec:  # noqa: C901 (one check per key, each naming it)
    path = Path(path)
    if not path.exists():
        raise ValueError(f"no spec file {path}")
    raw = _read(path, [])
    required = {"name", "episodes", "seeds", "trajectories", "variants"}
    missing = required - set(raw)
    if missing:
        raise ValueError(f"spec {path}: missing {sorted(missing)}")
    optional = {
        "baseline",
        "checkpoint_every",
        "eval_every",
        "eval_episodes",
        "env_kwargs",
        "snapshot_every",
        "extra_seeds",
        "eval_seed",
        "report_episodes",
    }
    unknown = set(raw) - required - optional
    if unknown:
        raise ValueError(f"spec {path}: unknown keys {sorted(unknown)}")
    spec = Spec(path=path, **raw)
    for key in ("episodes", "checkpoint_every", "eval_every", "eval_episodes"):
        if not is_count(getattr(spec, key), 1):
            raise ValueError(f"spec {path}: {key} must be an integer >= 1")
    if not (isinstance(spec.report_episodes, list) and all(is_count(e, 1) for e in spec.report_episodes)):
        raise ValueError(f"spec {path}: report_episodes must be a list of integers >= 1, got {spec.report_episodes!r}")
    if spec.eval_seed is not None and not is_count(spec.eval_seed, 0):
        raise ValueError(f"spec {path}: eval_seed must be an integer >= 0 or null, got {spec.eval_seed!r}")
    if not is_count(spec.snapshot_every, 0):
        raise ValueError(f"spec {path}: snapshot_every must be an integer >= 0 (0: no snapshots)")
    for t in spec.trajectories:
        if t not in TRAJECTORIES:
            raise ValueError(f"spec {path}: trajectory {t!r} is not one of {TRAJECTORIES}")
    for name, v in spec.variants.items():
        if v.get("algo") not in ALGOS:
            raise ValueError(f"spec {path}: variant {name!r} needs algo in {ALGOS}, got {v.get('algo')!r}")
        if "conf" not in v:
            raise ValueError(f"spec {path}: variant {name!r} needs a zoo config ('conf')")
        unknown = set(v) - {"algo", "conf", "hyperparams", "trajectories", "seeds", "episodes", "env_kwargs", "reward_scale",
                            "eval_trajectories", "scenario", "init_from", "critic_warmup"}  # fmt: skip
        if unknown:
            raise ValueError(f"spec {path}: variant {name!r} has unknown keys {sorted(unknown)}")
        for t in v.get("trajectories", spec.trajectories) if "init_from" in v else ():
            start = spec.init_from(name, t)
            if not (REPO_ROOT / start).is_file():
                raise ValueError(f"spec {path}: variant {name!r}: init_from {start!r} is not a saved model in the repository")
        if "scenario" in v:
            from envs.scenarios import scenario_kwargs

            try:
                scenario_kwargs(v["scenario"])
            except ValueError as exc:
                raise ValueError(f"spec {path}: variant {name!r}: {exc}") from None
        for key in ("trajectories", "eval_trajectories"):
            names = v.get(key, [])
            if not isinstance(names, list) or any(t not in TRAJECTORIES for t in names):
                raise ValueError(f"spec {path}: variant {name!r}: {key} must be a list of {TRAJECTORIES}, got {names!r}")
        spec._conf(v["conf"])
        episodes = v.get("episodes", spec.episodes)
        budgets = episodes.items() if isinstance(episodes, dict) else [(None, episodes)]
        if not budgets or any((t is not None and t not in TRAJECTORIES) or not is_count(e, 1) for t, e in budgets):
            raise ValueError(f"spec {path}: variant {name!r}: episodes must be an integer >= 1 or a mapping of "
                             f"trajectories to such integers, got {episodes!r}")  # fmt: skip
        if not is_count(v.get("critic_warmup", 0), 0):
            raise ValueError(f"spec {path}: variant {name!r}: critic_warmup must be an integer >= 0 (env steps), "
                             f"got {v['critic_warmup']!r}")  # fmt: skip
        scale = v.get("reward_scale", 1.0)
        if not (isinstance(scale, (int, float)) and scale > 0):
            raise ValueError(f"spec {path}: variant {name!r}: reward_scale must be a positive number, got {scale!r}")
    if spec.baseline is not None and spec.baseline not in spec.variants:
        raise ValueError(f"spec {path}: baseline {spec.baseline!r} is not a variant")
    _check_extra_seeds(spec, path)
    return spec


def _check_extra_seeds(spec: Spec, path: Path) -> None:
    """``extra_seeds`` names rows the spec has, each with new integer seeds."""
    if not isinstance(spec.extra_seeds, dict):
        raise ValueError(f"spec {path}: extra_seeds must map '<trajectory>/<variant>' to a list of seeds")
    rows = spec.rows()
    for row, seeds in spec.extra_seeds.items():
        if row not in rows:
            raise ValueError(f"spec {path}: extra_seeds names {row!r}, not one of the spec's rows {sorted(rows)}")
        if not (isinstance(seeds, list) and seeds and all(is_count(k, 0) for k in seeds)):
            raise ValueError(f"spec {path}: extra_seeds[{row!r}] must be a list of integer seeds >= 0, got {seeds!r}")
        twice = sorted({k for k in seeds if k in rows[row] or seeds.count(k) > 1})
        if twice:
            raise ValueError(f"spec {path}: extra_seeds[{row!r}] names seeds {twice} twice or that the row already has")
