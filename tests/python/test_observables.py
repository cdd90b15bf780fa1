"""The observable table from Python (observables.hpp; swarmc.simulation.OBSERVABLES):
each observable is an ensemble column equal to the simulated sample's value, a
sweep column, a margin where it has a constraint, and the renamed statistics
keys still read, with a DeprecationWarning."""

import json
import pickle
import warnings

import numpy as np
import pytest

import swarmc
from swarmc.renamed import Statistics
from swarmc.simulation import OBSERVABLES, SWEEP_OUTPUTS, observed


def budgeted():
    """Four craft with a delta-v budget and a launch dispersion: every observable varies by sample."""
    return swarmc.Scenario(swarm={"count": 4}, simulation={"t_final": 8.0, "outputs": 2},
                           constraints={"max_craft_delta_v": 5.0},
                           uncertainty={"samples": 4, "seed": 2, "launch_position": 0.2})


@pytest.fixture(scope="module")
def ens():
    return swarmc.ensemble(budgeted(), threads=1, progress=False)


def test_the_table_names_each_observable_once_with_its_pieces():
    names = [o["name"] for o in OBSERVABLES]
    assert names == ["min_separation", "min_clearance", "formation_error", "max_craft_delta_v", "lost"]
    for o in OBSERVABLES:
        assert o["description"] and o["label"], o
    bound = {o["bound_key"] for o in OBSERVABLES if o["bound_key"]}
    assert bound == {"min_separation", "min_clearance", "formation_tolerance", "max_craft_delta_v", "max_lost"}


def test_every_observable_is_an_ensemble_column_equal_to_its_sample_s_run(ens):
    for s in range(ens.samples):
        r = swarmc.simulate(ens.scenario(s))
        for o in OBSERVABLES:
            column = getattr(ens, o["name"])
            assert column.shape == (ens.samples,)
            assert column[s] == observed(r, o["name"]), (o["name"], s)  # the same bits
    assert np.ptp(ens.max_craft_delta_v) > 0  # the column varies: it is each sample's own
    assert set(ens.to_dict()) >= {o["name"] for o in OBSERVABLES}
    back = pickle.loads(pickle.dumps(ens))
    for o in OBSERVABLES:
        assert getattr(back, o["name"]).tobytes() == getattr(ens, o["name"]).tobytes()


def test_a_file_written_before_a_column_reads_it_as_unknown(ens):
    older = ens.to_dict()
    del older["max_craft_delta_v"]
    assert np.isnan(swarmc.EnsembleResult(older).max_craft_delta_v).all()


def test_sweep_columns_are_the_observables(tmp_path):
    sc = budgeted()
    table = swarmc.sweep(sc, {"C_h": [0.8, 1.2]}, progress=False)
    for o in OBSERVABLES:
        assert o["name"] in SWEEP_OUTPUTS and o["name"] in table.columns
    r = swarmc.simulate(sc, params={"C_h": 0.8})
    assert table["max_craft_delta_v"].iloc[0] == r.max_craft_delta_v
    assert table["lost"].iloc[0] == 0.0
    with pytest.raises(ValueError, match="observable = 'nope'"):
        observed(r, "nope")


def test_ensemble_json_names_its_quantile_by_alpha(ens):
    d = ens.to_dict()
    assert d["alpha"] == 0.9
    assert d["quantile"] == pytest.approx(np.quantile(ens.fuel, 0.9), rel=1e-14)
    assert d["cvar"] == ens.cvar(0.9)
    assert "quantile_90" not in d  # renamed (CHANGELOG.md)


def test_renamed_statistics_keys_warn_and_read_the_new_one():
    v = Statistics({"violations": {"min_separation": 2}, "quantile": 3.5})
    with pytest.warns(DeprecationWarning, match="'by_constraint' is now 'violations'"):
        assert v["by_constraint"] == {"min_separation": 2}
    with pytest.warns(DeprecationWarning, match="'quantile_90' is now 'quantile'"):
        assert v.get("quantile_90") == 3.5
    assert "by_constraint" in v and "nope" not in v
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the new names never warn
        assert v["violations"] == {"min_separation": 2}
    old = Statistics({"by_constraint": {"max_lost": 1}})  # a record written before the rename
    assert old["violations"] == {"max_lost": 1}
    assert json.loads(json.dumps(old)) == {"violations": {"max_lost": 1}}
    assert pickle.loads(pickle.dumps(old)) == old
