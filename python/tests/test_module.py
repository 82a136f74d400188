"""The forage module against the forage command line: the same numbers, the
same validation, the same files."""
import csv
import math
import threading

import numpy as np
import pytest

import forage
from conftest import SMALL, SOURCE, run_forage, small_settings_arguments

CSV_COLUMNS = ["delivered", "collisions", "pheromones_laid", "site_fidelity_returns", "uniform_strategy_choices",
               "clustered_strategy_choices", "initially_isolated_resources", "initial_resources"]


def read_csv(path):
    """The rows of a forage CSV, past its provenance comments."""
    with open(path, newline="") as file:
        return list(csv.DictReader(line for line in file if not line.startswith("#")))


def cli_trials(strategy, distribution, trials, seed, tmp_path, name="trials.csv", extra=()):
    out = tmp_path / name
    run_forage("evaluate", strategy, "-d", distribution, "--trials", trials, "--seed", seed, "--threads", 2,
               "--csv", out, *small_settings_arguments(), *extra)
    return read_csv(out)


def expect_same_as_cli(columns, row, cli_rows):
    """Row `row` of evaluate()'s arrays equals the CLI's CSV, column by column, as the CSV prints them."""
    assert len(cli_rows) == columns["delivered"].shape[1]
    for trial, cli in enumerate(cli_rows):
        for column in CSV_COLUMNS:
            assert int(cli[column]) == columns[column][row, trial], (column, trial)
        assert cli["deliveries_per_minute"] == f"{columns['deliveries_per_minute'][row, trial]:.4f}"
        assert cli["distance_driven"] == f"{columns['distance_driven'][row, trial]:.3f}"
        assert cli["placed_distribution"] == columns["placed_distribution"][row, trial]


def test_version_and_genome_spec():
    assert forage.__version__ and run_forage("--version").stdout.split()[1] == forage.__version__
    assert forage.__commit__
    spec = forage.genome_spec()
    assert spec["names"] == ["p_s", "p_r", "omega", "lambda_id", "lambda_sf", "lambda_lp", "lambda_pd"]
    assert spec["keys"][0] == "probability_of_switching_to_search"
    assert np.all(spec["low"] < spec["high"])
    assert spec["draw"][3] == "exponential" and spec["draw"][0] == "uniform"


def test_initial_genomes_are_the_ga_first_generation(tmp_path):
    genomes = forage.initial_genomes(8, seed=21)
    spec = forage.genome_spec()
    assert genomes.shape == (8, 7)
    assert np.all(genomes >= spec["low"]) and np.all(genomes <= spec["high"])
    assert np.array_equal(genomes, forage.initial_genomes(8, seed=21))
    assert not np.array_equal(genomes, forage.initial_genomes(8, seed=22))
    # The default is the GA's default encoding (scaled); the natural draw is another.
    natural = forage.initial_genomes(8, seed=21, encoding="natural")
    assert np.array_equal(genomes, forage.initial_genomes(8, seed=21, encoding="scaled"))
    assert not np.array_equal(genomes, natural)
    assert np.all(natural >= spec["low"]) and np.all(natural <= spec["high"])
    p_r = spec["names"].index("p_r")
    assert spec["knee"][p_r] > 0 and spec["knee"][0] == 0
    assert np.sum(forage.initial_genomes(200, seed=3)[:, p_r] < 0.01) > 3 * np.sum(
        forage.initial_genomes(200, seed=3, encoding="natural")[:, p_r] < 0.01)
    with pytest.raises(ValueError, match="encoding 'log'"):
        forage.initial_genomes(2, encoding="log")
    # The best genome of forage evolve's generation 0 (seed 21) is one of them, bit for bit.
    run_forage("evolve", "-d", "uniform", "--out", tmp_path / "run", "--seed", 21, "--set", "population=8",
               "--set", "generations=1", "--set", "trials=2", *small_settings_arguments())
    row = read_csv(tmp_path / "run" / "history.csv")[0]
    best = np.array([float(row[name]) for name in spec["names"]])
    assert any(np.array_equal(best, genome) for genome in genomes)


def test_evaluate_genomes_equals_forage_evaluate(tmp_path, small):
    genomes = forage.initial_genomes(3, seed=4)
    columns = forage.evaluate(genomes, "clustered", trials=4, seed=9, threads=2, scenario=small)
    assert columns["delivered"].shape == (3, 4)
    assert columns["delivered"].sum() > 0  # the comparison is not of zeros
    for row, genome in enumerate(genomes):
        path = tmp_path / f"genome{row}.yaml"
        forage.cpfa_strategy(genome, name=f"genome{row}").save(str(path))
        expect_same_as_cli(columns, row, cli_trials(path, "clustered", 4, 9, tmp_path, f"genome{row}.csv"))


def test_evaluate_shipped_strategies_equals_forage_evaluate(tmp_path, small):
    names = ["CPFA_u", "adma", "ddsa"]
    strategies = [forage.load_strategy(name) for name in names]
    assert [strategy.algorithm for strategy in strategies] == ["cpfa", "adma", "ddsa"]
    columns = forage.evaluate(strategies, "powerlaw", trials=3, seed=5, scenario=small)
    for row, name in enumerate(names):
        expect_same_as_cli(columns, row, cli_trials(name, "powerlaw", 3, 5, tmp_path, f"{name}.csv"))
    one = forage.evaluate(strategies[1], "powerlaw", trials=3, seed=5, scenario=small)
    assert np.array_equal(one["delivery_hash"][0], columns["delivery_hash"][1])


def test_results_do_not_depend_on_threads_or_batch_position(small):
    genomes = forage.initial_genomes(5, seed=2)
    one = forage.evaluate(genomes, "uniform", trials=3, seed=1, threads=1, scenario=small)
    two = forage.evaluate(genomes, "uniform", trials=3, seed=1, threads=2, scenario=small)
    alone = forage.evaluate(genomes[3], "uniform", trials=3, seed=1, scenario=small)
    for column in one:
        assert np.array_equal(one[column], two[column]), column
    assert np.array_equal(alone["delivery_hash"][0], one["delivery_hash"][3])


def test_evaluate_releases_the_gil():
    # While one Python thread evaluates, another keeps running Python code.
    genomes = forage.initial_genomes(4, seed=3)
    scenario = forage.Scenario(duration=600)
    counter = [0]
    done = threading.Event()
    worker = threading.Thread(target=lambda: (forage.evaluate(genomes, "uniform", trials=2, threads=1,
                                                              scenario=scenario), done.set()))
    worker.start()
    while not done.is_set():
        counter[0] += 1
    worker.join()
    assert counter[0] > 10000


def test_bad_input_raises_value_error_naming_what_was_expected(small, tmp_path):
    with pytest.raises(ValueError, match="robots"):
        forage.Scenario(robots=0)
    with pytest.raises(ValueError, match="did you mean 'robots'"):
        forage.Scenario(robts=5)
    # The keyword is named, not the command line's --set (issue 33, cut 7).
    with pytest.raises(ValueError) as refused:
        forage.Scenario(duration="soon")
    assert "--set" not in str(refused.value) and "Scenario: duration=soon" in str(refused.value)
    # A dict where a Scenario is expected says what to write instead of a cast error.
    with pytest.raises(TypeError, match=r"expected a forage.Scenario, got dict .*forage.Scenario\(duration=60\)"):
        forage.evaluate(forage.initial_genomes(1), "uniform", scenario={"duration": 60})
    with pytest.raises(ValueError, match="distribution"):
        forage.evaluate(forage.initial_genomes(1), "clumped", scenario=small)
    genome = forage.initial_genomes(1)[0].copy()
    genome[1] = 2.0
    with pytest.raises(ValueError, match=r"p_r = 2 is outside its bounds \[0, 1\]"):
        forage.evaluate(genome, "uniform", scenario=small)
    with pytest.raises(ValueError, match="expected 7 values"):
        forage.evaluate(np.zeros((2, 6)), "uniform", scenario=small)
    with pytest.raises(ValueError, match="trials"):
        forage.evaluate(forage.initial_genomes(1), "uniform", trials=0, scenario=small)
    with pytest.raises(ValueError, match="no_such_strategy"):
        forage.load_strategy("no_such_strategy")
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots: 6\nduration: -5\n")
    with pytest.raises(ValueError, match="bad.yaml:2"):
        forage.Scenario(str(bad))


def test_scenarios_from_default_file_and_keywords(tmp_path):
    default = forage.Scenario()
    assert default.settings["robots"] == 24 and isinstance(default.settings["robots"], int)
    changed = forage.Scenario(robots=6, duration=90.5, arena_size=10)
    assert changed.settings["robots"] == 6 and changed.settings["duration"] == 90.5
    path = tmp_path / "scenario.yaml"
    path.write_text(changed.to_yaml())
    from_file = forage.Scenario(str(path), robots=8)
    assert from_file.settings == {**changed.settings, "robots": 8}
    assert forage.Scenario(**changed.settings).to_yaml() == changed.to_yaml()


def test_a_scenario_starts_from_the_resources_of_a_file(tmp_path):
    layout = tmp_path / "layout.csv"
    layout.write_text("x,y\n1.5,1\n-2,3.25\n4,-4\n")
    scenario = forage.Scenario(resources_file=str(layout), robots=6, arena_size=10, duration=60)
    assert scenario.settings["resources"] == 3
    assert scenario.settings["resources_file"] == str(layout)
    assert scenario.settings["resources_file_hash"].startswith("xxh64:")
    assert forage.Scenario(**scenario.settings).to_yaml() == scenario.to_yaml()
    trial = forage.trace(forage.load_strategy("CPFA_c"), "clustered", seed=4, interval=60.0, scenario=scenario)
    assert [tuple(xy) for xy in trial["resources_start"]] == [(1.5, 1.0), (-2.0, 3.25), (4.0, -4.0)]
    with pytest.raises(ValueError, match="layout.csv:2: y must be a number"):
        layout.write_text("x,y\n1,one\n")
        forage.Scenario(resources_file=str(layout))


def test_strategy_files_round_trip(tmp_path):
    genome = forage.initial_genomes(1, seed=8)[0]
    strategy = forage.cpfa_strategy(genome, name="mine", evolved_for="clustered")
    path = tmp_path / "mine.yaml"
    strategy.save(str(path))
    loaded = forage.load_strategy(str(path))
    assert loaded.name == "mine" and loaded.evolved_for == "clustered"
    assert np.array_equal(loaded.genome, genome)  # bit for bit through the YAML text
    # The saved file says which forage made it (issue 33, cut 9).
    assert path.read_text().startswith("# forage ") and " commit " in path.read_text().splitlines()[0]
    with pytest.raises(ValueError, match="exists"):
        strategy.save(str(path))
    strategy.save(str(path), overwrite=True)
    adma = forage.load_strategy("adma")
    assert adma.parameters["pickup_threshold"] > 0 and adma.parameters["uniform_strategy"].shape == (7,)
    with pytest.raises(ValueError, match="not a CPFA"):
        adma.genome


def test_adma_parameters_report_its_reading(tmp_path):
    # Today's reading: the hill with n = 2, the survey's reach, active trails, CPFA_c kept.
    today = forage.load_strategy("adma").parameters
    assert (today["response"], today["response_exponent"], today["pickup_region"], today["pickup_radius"],
            today["nest_stimulus"], today["nest_window"], today["nest_returns_to_uniform"]) == (
                "hill", 2.0, "survey", None, "active", None, False)
    assert today["pickup_count"] is None and today["nest_count"] is None
    params = SOURCE / "params"
    head = (f"algorithm: adma\nuniform_strategy: {params / 'CPFA_u.yaml'}\n"
            f"clustered_strategy: {params / 'CPFA_c.yaml'}\n")
    gate = tmp_path / "gate.yaml"
    gate.write_text(head + "pickup_threshold: 0.9\nnest_threshold: 0.5\nresponse: gate\npickup_count: 1\n"
                    "nest_count: 5\npickup_region: radius\npickup_radius: 0.4\nnest_stimulus: recent\n"
                    "nest_window: 120\nnest_returns_to_uniform: true\n")
    read = forage.load_strategy(str(gate)).parameters
    assert (read["response"], read["response_exponent"], read["pickup_count"], read["nest_count"]) == (
        "gate", None, 1.0, 5.0)
    assert (read["pickup_region"], read["pickup_radius"], read["nest_stimulus"], read["nest_window"]) == (
        "radius", 0.4, "recent", 120.0)
    assert read["nest_returns_to_uniform"] is True and read["pickup_threshold"] == 0.9
    steep = tmp_path / "steep.yaml"
    steep.write_text(head + "response_exponent: 4\n")
    assert forage.load_strategy(str(steep)).parameters["response_exponent"] == 4.0


def test_trace_is_the_same_trial_as_evaluate(small):
    strategy = forage.load_strategy("CPFA_c")
    # seed is the base seed, as evaluate()'s (issue 33, cuts 7 and 8: it was the trial's own seed).
    trace = forage.trace(strategy, "clustered", seed=7, trial=2, interval=2.0, scenario=small)
    columns = forage.evaluate(strategy, "clustered", trials=3, seed=7, scenario=small)
    assert trace["result"]["delivery_hash"] == columns["delivery_hash"][0, 2]
    assert trace["delivered"][-1] == columns["delivered"][0, 2]
    samples = trace["time"].shape[0]
    assert trace["x"].shape == (samples, SMALL["robots"]) and trace["state"].shape == trace["x"].shape
    assert trace["time"][0] == 0 and np.all(np.diff(trace["time"]) > 0)
    assert np.all(np.diff(trace["delivered"]) >= 0)
    # The replay's states (issue 33, cut 7: the trace had its own codes, 2 for carrying).
    assert set(np.unique(trace["state"])) <= {0, 1, 2, 3}
    # A delivery means some robot was seen carrying (the swarm may deliver nothing in a short run).
    assert trace["delivered"][-1] == 0 or 3 in trace["state"]
    half = SMALL["arena_size"] / 2
    assert np.all(np.abs(trace["x"]) < half) and np.all(np.abs(trace["y"]) < half)
    placed = trace["result"]["initial_resources"]
    assert trace["resources_start"].shape == (placed, 2)
    assert trace["resources_end"].shape[0] == placed - trace["delivered"][-1] - np.sum(trace["state"][-1] == 3)
    first = forage.trace(strategy, "clustered", seed=7, interval=2.0, scenario=small)
    assert first["result"]["delivery_hash"] == columns["delivery_hash"][0, 0]
    with pytest.raises(ValueError, match="trial = -1"):
        forage.trace(strategy, "clustered", seed=7, trial=-1, scenario=small)


def test_a_replay_read_back_is_the_trial_it_recorded(small, tmp_path):
    replay = tmp_path / "run.replay"
    run_forage("record", "CPFA_c", "-d", "clustered", "--seed", 7, "--trial", 2, "--every", 2, "-o", replay,
               *small_settings_arguments())
    read = forage.read_replay(replay)
    trace = forage.trace(forage.load_strategy("CPFA_c"), "clustered", seed=7, trial=2, interval=2.0, scenario=small)
    assert read["ticks_per_second"] == trace["ticks_per_second"]
    assert np.array_equal(read["tick"] / read["ticks_per_second"], trace["time"])
    assert np.array_equal(read["delivered"], trace["delivered"])
    assert np.array_equal(read["state"], trace["state"])
    # Positions are stored in 16 bits: within one step of the arena's 65535.
    assert np.abs(read["x"] - trace["x"]).max() <= SMALL["arena_size"] / 65535
    assert np.abs(read["y"] - trace["y"]).max() <= SMALL["arena_size"] / 65535
    assert np.allclose(read["placements"][0]["resources"], trace["resources_start"], atol=1e-6)
    deliveries = read["events"]["resource"] < 0
    assert deliveries.sum() == trace["delivered"][-1] > 0
    assert (~deliveries).sum() >= deliveries.sum()
    assert read["header"]["world"]["robots"] == SMALL["robots"]


def test_a_cut_replay_is_refused_naming_the_file(small, tmp_path):
    replay = tmp_path / "run.replay"
    run_forage("record", "CPFA_u", "-d", "uniform", "-o", replay, *small_settings_arguments())
    replay.write_bytes(replay.read_bytes()[:-20])
    with pytest.raises(ValueError, match="run.replay"):
        forage.read_replay(replay)


def test_statistics_match_numpy():
    rng = np.random.default_rng(3)
    a, b = rng.normal(10, 2, 30), rng.normal(11, 3, 25)
    summary = forage.summarise(a)
    assert summary["count"] == 30
    assert math.isclose(summary["mean"], a.mean(), rel_tol=1e-12)
    assert math.isclose(summary["sd"], a.std(ddof=1), rel_tol=1e-12)
    assert math.isclose(summary["median"], np.percentile(a, 50), rel_tol=1e-12)
    assert math.isclose(summary["q1"], np.percentile(a, 25), rel_tol=1e-12)
    test = forage.welch_t_test(a, b)
    se = math.sqrt(a.var(ddof=1) / 30 + b.var(ddof=1) / 25)
    assert math.isclose(test["t"], (a.mean() - b.mean()) / se, rel_tol=1e-12)
    assert 0 < test["p_two_tailed"] < 1
    assert math.isclose(forage.welch_t_test(b, a)["p_two_tailed"], test["p_two_tailed"], rel_tol=1e-12)
    # The interval is compare's and evaluate's bootstrap (issue 33, cut 4): a skewed
    # sample whose t-interval goes below zero keeps within [min, max].
    skewed = np.array([0, 0, 0, 1, 2, 0, 0, 450, 0, 3], dtype=float)
    t_low = skewed.mean() - 2.262 * skewed.std(ddof=1) / math.sqrt(10)
    assert t_low < 0
    interval = forage.summarise(skewed, seed=7)
    assert 0 <= interval["ci95_low"] < interval["mean"] < interval["ci95_high"] <= 450
    assert forage.summarise(skewed, seed=7) == interval
    share = forage.share_of(3, 10)
    assert share["ci95_low"] < 0.3 < share["ci95_high"]
    assert forage.format_p_value(1e-6) == "<0.0001"
    with pytest.raises(ValueError):
        forage.summarise(np.array([]))


def test_installs_into_a_prefix(tmp_path):
    import os
    import subprocess
    import sys
    build = os.environ.get("FORAGE_BUILD_DIR")
    if not build:
        pytest.skip("FORAGE_BUILD_DIR is set by ctest")
    subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", tmp_path], check=True,
                   capture_output=True)
    [module] = list(tmp_path.rglob("forage*.so"))
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    environment["PYTHONPATH"] = str(module.parent)
    result = subprocess.run([sys.executable, "-c", "import forage; print(forage.__file__); "
                             "print(forage.evaluate(forage.load_strategy('CPFA_u').genome, 'uniform', trials=2, "
                             "scenario=forage.Scenario(duration=60))['delivered'].shape)"],
                            capture_output=True, text=True, env=environment, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == [str(module), "(1, 2)"]
