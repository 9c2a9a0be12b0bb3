"""Fidelity (thesis 4.2, table 4.2): the thesis's x_sym scored by the thesis's fitness, through ``tfs``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs


def test_evaluate_x_sym_prints_every_term_and_scores_as_the_thesis(tmp_path: Path) -> None:
    out = tmp_path / "x_sym.json"
    run = tfs("optimize", "--evaluate", "x_sym", "--objective", "op1", "--json", str(out))
    assert run.returncode == 0, run.stderr
    for term in ("f1", "f2", "f3", "s1", "s2", "s3", "s4", "s5", "fitness = C_max - f - P"):
        assert term in run.stdout
    data = json.loads(out.read_text())
    assert data["fitness"] == pytest.approx(1309.0, rel=0.10)  # thesis: 1309 of C_max 1400
    assert data["fitness"] == pytest.approx(1400.0 - data["objective_value"] - data["penalty"])
    assert set(data["terms"]) >= {f"f{i}" for i in (1, 2, 3)} | {f"s{i}" for i in range(1, 6)}


def test_evaluate_without_targets_names_the_missing_field() -> None:
    run = tfs("optimize", "--evaluate", "x_hoap_sagittal", "--robot", "nusbip")  # no target fields in the file
    assert run.returncode == 2
    assert "target_step_length_m" in run.stderr and "Traceback" not in run.stderr
