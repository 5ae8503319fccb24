"""Experiment specs: their keys, their checks, and the published specs."""

import numpy as np
import pytest

from sb3_mpqdpg.experiments import load_spec, markdown_table, report, run_spec, table_rows
from sb3_mpqdpg.experiments.tables import best_eval_within, runs_table, seeds_table

from experiment_helpers import REPO, read_rows, write_spec, write_training_totals


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT3]\nvariants: {}\n", "RT3"),
        ("name: x\nepisodes: 0\nseeds: [0]\ntrajectories: [RT1]\nvariants: {}\n", "episodes"),
        ("name: x\nepisodes: true\nseeds: [0]\ntrajectories: [RT1]\nvariants: {}\n", "episodes must be an integer"),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: sac, conf: zoo_configs/td3.yml}}\n",
            "algo",
        ),
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: td3, conf: nope.yml}}\n", "nope.yml"),
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\n", "missing"),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: td3, conf: zoo_configs/td3.yml, episodes: 0}}\n",
            "'a': episodes",
        ),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nbaseline: b\nvariants: {a: {algo: td3, conf: zoo_configs/td3.yml}}\n",
            "baseline",
        ),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: td3, conf: zoo_configs/td3.yml, scenario: storm}}\n",
            "unknown scenario 'storm'",
        ),
    ],
)
def test_bad_specs(tmp_path, text, message):
    path = tmp_path / "bad.yml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_spec(path)


def test_a_spec_that_extends_another_runs_its_runs_further_and_the_first_report_keeps_its_episodes(tmp_path):
    out = tmp_path / "out"
    first = load_spec(write_spec(tmp_path, name="base", episodes=3, seeds="[0]", extra_variant=False, checkpoint_every=3))
    run_spec(first, out, executor="serial")
    before, seeds_before, (cfg,) = markdown_table(first, out), seeds_table(first, out), first.runs()
    best_before = best_eval_within(cfg, out)
    run_line = next(line for line in runs_table(first, out).splitlines() if line.startswith(f"| {cfg.name} |"))
    (tmp_path / "longer.yml").write_text("extends: base.yml\nepisodes: 6\n")
    longer = load_spec(tmp_path / "longer.yml")
    assert longer.name == "base" and longer.variants == first.variants and longer.env_kwargs == first.env_kwargs
    assert [c.name for c in longer.runs()] == [c.name for c in first.runs()] and longer.runs()[0].episodes == 6
    (result,) = run_spec(longer, out, executor="serial")  # the same folder, from the final checkpoint at 3
    assert result["episodes"] == 6 and result["resumes"] == 1
    assert len(read_rows(first.runs()[0].folder(out) / "episodes.csv")) == 6
    assert markdown_table(first, out) == before  # the first spec's table still reads episodes 1-3
    assert markdown_table(longer, out) != before
    folder = cfg.folder(out)
    with np.load(folder / "best_eval.npz") as data:  # as if the extension had evaluated better than ever, at 6
        np.savez(folder / "best_eval.npz", **{**dict(data), "eval_reward": 0.0, "episode": 6})
    assert best_before is not None and best_eval_within(cfg, out) == best_before  # evaluations 4 and 6 not counted
    assert seeds_table(first, out) == seeds_before  # best evaluations of episodes 1-3, from eval.csv
    now = next(line for line in runs_table(first, out).splitlines() if line.startswith(f"| {cfg.name} |"))
    assert now == run_line  # 3 episodes, finished, the wall time at 3, no resume within 3, the best evaluation
    assert "| 6 | yes |" in runs_table(longer, out)
    (folder / "done.json").unlink()  # as while the longer spec is still running: still finished for the first
    text = report(first, out, tmp_path / "figures")  # Fig. 8: the path of the best evaluation within 3 is not kept
    assert table_rows(first, out)[1] == [] and "Missing" not in text
    (tmp_path / "loop.yml").write_text("extends: loop.yml\n")
    with pytest.raises(ValueError, match="extends it back"):
        load_spec(tmp_path / "loop.yml")
    (tmp_path / "orphan.yml").write_text("extends: gone.yml\n")
    with pytest.raises(ValueError, match="does not exist"):
        load_spec(tmp_path / "orphan.yml")


def test_extra_seeds_add_a_seed_to_one_row_and_the_row_holds_it(tmp_path):
    base = write_spec(tmp_path, name="rows", episodes=3)
    base.write_text(base.read_text().replace("trajectories: [RT1]", "trajectories: [RT1, RT2]"))
    (tmp_path / "more.yml").write_text("extends: rows.yml\nextra_seeds: {RT2/mpqdpg-n2: [2]}\n")
    spec = load_spec(tmp_path / "more.yml")
    names = [c.name for c in spec.runs()]
    assert names == [*(c.name for c in load_spec(base).runs()), "RT2/mpqdpg-n2/seed_2"]  # after the row's own seeds
    out = tmp_path / "out"
    rewards = {("ddpg", 0): [-90, -60, -60], ("ddpg", 1): [-30, -20, -20], ("mpqdpg-n2", 0): [-90, -30, -30],
               ("mpqdpg-n2", 1): [-50], ("mpqdpg-n2", 2): [-70, -50, -10]}  # fmt: skip
    write_training_totals(spec, out, rewards)
    rows, missing = table_rows(spec, out)
    # RT2 n = 2 on seeds 0 and 2: R = [-80, -40, -20], window 2..3, R_av -30; DDPG R_av -40, on seed 0 -60
    assert rows[("RT2", "mpqdpg-n2")].seed_ids == (0, 2) and rows[("RT1", "mpqdpg-n2")].seed_ids == (0,)
    assert missing == ["RT1/mpqdpg-n2/seed_1: 1 of 3 episodes (not in the table)",
                       "RT2/mpqdpg-n2/seed_1: 1 of 3 episodes (not in the table)"]  # fmt: skip
    text = report(spec, out, tmp_path / "figures")
    assert text.startswith("# rows: 3 episodes, seeds [0, 1], RT2/mpqdpg-n2 also [2]\n")
    assert "| mpqdpg-n2 | 2 | 3 | -20.0 | -30.0 | 10.0 | 0.25 (0.50 on seed 0) |" in text
    assert "| RT2 | mpqdpg-n2 | 2 | -30.0 | -10.0 |" in text  # seed by seed
    assert load_spec(base).runs() == [c for c in spec.runs() if c.seed != 2]  # the base spec's rows unchanged
    for extra, message in [("{RT3/ddpg: [2]}", "not one of the spec's rows"), ("{RT2/ddpg: [1]}", "already has"),
                           ("{RT2/ddpg: [2, 2]}", "twice"), ("{RT2/ddpg: 2}", "list of integer seeds"),
                           ("[RT2/ddpg]", "must map")]:  # fmt: skip
        (tmp_path / "bad.yml").write_text(f"extends: rows.yml\nextra_seeds: {extra}\n")
        with pytest.raises(ValueError, match=message):
            load_spec(tmp_path / "bad.yml")


def test_published_specs_load_and_publish_gives_each_row_its_budget():
    publish = load_spec(REPO / "experiments" / "publish.yml")
    budgets = {c.name: c.episodes for c in publish.runs()}
    assert len(budgets) == 29 and {"RT2/ddpg/seed_3", "RT2/mpqdpg-n2/seed_3"} <= set(budgets)
    longer = {name: e for name, e in budgets.items() if e != 1500}
    assert longer == {**{f"RT1/mpqdpg-n4/seed_{k}": 2000 for k in (0, 1, 2)},
                      **{f"RT2/mpqdpg-n2/seed_{k}": 2000 for k in (0, 1, 2, 3)},
                      **{f"RT2/mpqdpg-n4/seed_{k}": 2500 for k in (0, 1, 2)}}  # fmt: skip
    # read to 1500 (Table I): every row at the paper's budget; to 1000: the first reports' length
    assert {c.episodes for c in publish.upto(1500).runs()} == {1500}
    assert {c.episodes for c in publish.upto(1000).runs()} == {1000} and publish.report_episodes == [1000, 1500]
    assert [c.name for c in publish.upto(1000).runs()] == [c.name for c in publish.runs()]
    with pytest.raises(ValueError, match="episodes must be an integer"):
        publish.upto(0)


def test_a_per_trajectory_budget_names_known_trajectories(tmp_path):
    good = "name: x\nepisodes: 4\nseeds: [0]\ntrajectories: [RT1, RT2]\nvariants:\n  a: {algo: td3, conf: zoo_configs/td3.yml, episodes: BUDGET}\n"
    (tmp_path / "x.yml").write_text(good.replace("BUDGET", "{RT2: 9}"))
    assert [c.episodes for c in load_spec(tmp_path / "x.yml").runs()] == [4, 9]
    for bad in ("{RT3: 9}", "{RT2: 0}", "{}"):
        (tmp_path / "x.yml").write_text(good.replace("BUDGET", bad))
        with pytest.raises(ValueError, match="mapping of trajectories"):
            load_spec(tmp_path / "x.yml")


def test_published_specs_load():
    for name in ("paper.yml", "publish.yml", "pilot.yml", "learns_better.yml", "tracking.yml"):
        spec = load_spec(REPO / "experiments" / name)
        assert spec.runs()
    paper = load_spec(REPO / "experiments" / "paper.yml")
    assert paper.episodes == 1500 and len(paper.seeds) == 5 and set(paper.trajectories) == {"RT1", "RT2"}


def test_only_selects_runs_by_name(tmp_path):
    from sb3_mpqdpg.experiments.scheduling import select_runs

    spec = load_spec(REPO / "experiments" / "publish.yml")
    assert len(select_runs(spec)) == len(spec.runs()) == 29
    picked = select_runs(spec, ["RT2/mpqdpg-n?/seed_0"])
    assert [r.name for r in picked] == [f"RT2/mpqdpg-n{n}/seed_0" for n in (2, 4, 3, 5, 6)]  # the spec's order
    assert [r.name for r in select_runs(spec, ["RT1/mpqdpg-n2-random/*", "RT2/ddpg/seed_2"])] == [  # the patterns' order
        "RT1/mpqdpg-n2-random/seed_0",
        "RT1/mpqdpg-n2-random/seed_1",
        "RT1/mpqdpg-n2-random/seed_2",
        "RT2/ddpg/seed_2",
    ]
    assert [r.name for r in select_runs(spec, ["RT2/ddpg/seed_2", "RT2/ddpg/*"])] == [  # each run once, with its first
        "RT2/ddpg/seed_2",
        "RT2/ddpg/seed_0",
        "RT2/ddpg/seed_1",
        "RT2/ddpg/seed_3",
    ]
    with pytest.raises(ValueError, match="matches none"):
        select_runs(spec, ["RT3/*"])


def test_a_variants_scenario_gives_its_runs_the_scenarios_env_options_under_its_own(tmp_path):
    from envs.scenarios import scenario_kwargs

    path = tmp_path / "robust.yml"
    path.write_text("name: r\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nenv_kwargs: {observation: tracking, max_rudder_rate: 1.0}\n"
                    "variants: {a: {algo: td3, conf: zoo_configs/td3.yml, scenario: combined, env_kwargs: {thrust_time_constant: 2.0}}}\n")  # fmt: skip
    (run,) = load_spec(path).runs()
    assert run.env_kwargs == {**scenario_kwargs("combined"), "observation": "tracking", "thrust_time_constant": 2.0}
    runs = {r.variant: r for r in load_spec(REPO / "experiments" / "robust.yml").runs() if r.trajectory == "RT1"}
    robust, finetuned, warmup = runs["ddpg-randomised"], runs["ddpg-finetuned"], runs["td3-finetuned-warmup"]
    assert warmup.critic_warmup == 20000 and robust.critic_warmup == finetuned.critic_warmup == 0
    assert robust.env_kwargs == {"observation": "tracking", "reward": "log", **scenario_kwargs("combined")}
    assert finetuned.env_kwargs == robust.env_kwargs and robust.init_from is None
    assert finetuned.init_from == "trained_agents/ddpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip"
