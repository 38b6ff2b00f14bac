"""``wbc bench ik`` runs and writes the JSON schema of the issue (no timing asserted)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from wbc.bench import ik


def test_bench_ik_writes_engines_with_the_required_keys(tmp_path: Path) -> None:
    parser = argparse.ArgumentParser()
    ik.add_arguments(parser)
    out = tmp_path / "ik.json"
    args = parser.parse_args(["--ticks", "6", "--solvers", "quadprog", "--json", str(out)])
    assert ik.run(args) == 0
    data = json.loads(out.read_text())
    engines = data["engines"]
    assert data["com_sway_m"] == ik.COM_SWAY["talos"]
    assert {e["name"] for e in engines} == {"wbc", "placo", "pink"}
    required = {"name", "solver", "median_us", "p90_us", "p99_us", "ratio_to_placo"}
    for e in engines:
        assert required <= set(e)
        assert e["failures"] == 0, e
        assert e["median_us"] > 0 and e["p90_us"] >= e["median_us"]
    placo = next(e for e in engines if e["name"] == "placo")
    assert placo["ratio_to_placo"] == 1.0
    assert any(
        e["name"] == "wbc" and e["solver"] == "quadprog" and e["mode"] == "qp" for e in engines
    )
