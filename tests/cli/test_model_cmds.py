"""``acdm model``, ``acdm fk`` and ``acdm dh``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.cli.conftest import EXAMPLES, run_cli

PAPER = str(EXAMPLES / "paper-6dof.yaml")


def test_model_prints_the_papers_model() -> None:
    result = run_cli("model", PAPER)
    assert result.code == 0, result.err
    out = result.out
    assert "R¹ · R² · R³ · R⁴ · R⁵ · R⁶" in out
    assert "580 N·m" in out and "Type3" in out
    # Table 2 rows and Equation (4)'s rows, as printed
    assert "3  R      pi                 254           0         pi/2" in out  # alpha a d theta
    assert "[  0     0  -1  -469]" in out
    assert "home pose (q = 0):" in out and "1394" in out


def test_model_json_has_exact_matrices_and_home_pose() -> None:
    result = run_cli("model", PAPER, "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    ee = data["end_effectors"][0]
    assert ee["A"]["A_1"]["matrix"][2] == ["0", "0", "1", "420"]
    assert ee["A"]["A_6"]["matrix"][1] == ["0", "0", "1", "251"]
    assert np.allclose(ee["home_pose"], [[1, 0, 0, 0], [0, 1, 0, -111], [0, 0, 1, 1394],
                                         [0, 0, 0, 1]])
    assert data["dof"] == 6 and data["units"]["length"] == "mm"


def test_model_writes_markdown_and_latex_reports(tmp_path: Path) -> None:
    md, tex = tmp_path / "r.md", tmp_path / "r.tex"
    result = run_cli("model", PAPER, "--markdown", str(md), "--latex", str(tex))
    assert result.code == 0, result.err
    markdown = md.read_text(encoding="utf-8")
    assert "## Modified D-H table" in markdown and "$$" in markdown
    assert r"c\theta_{1}" in markdown
    latex = tex.read_text(encoding="utf-8")
    assert latex.startswith(r"\documentclass") and latex.rstrip().endswith(r"\end{document}")
    assert r"\begin{bmatrix}" in latex and "420" in latex


def test_model_of_a_tree_reports_each_end_effector() -> None:
    result = run_cli("model", str(EXAMPLES / "torso-two-arms.yaml"))
    assert result.code == 0, result.err
    assert "end effector R4" in result.out and "end effector R7" in result.out


def test_fk_matches_reference_case() -> None:
    result = run_cli("fk", PAPER, "--q", "0.1, 0.2, 0.3, 0.4, 0.5, 0.6", "--format", "json")
    assert result.code == 0, result.err
    T = np.array(json.loads(result.out)["tool"]["R6"])
    assert abs(T[0, 3] - -33.79347215) < 1e-8 and abs(T[2, 3] - 1361.516494303) < 1e-8


def test_fk_degrees_and_expressions() -> None:
    a = json.loads(run_cli("fk", PAPER, "--q", "90 0 0 0 0 0", "--deg", "--format", "json").out)
    b = json.loads(run_cli("fk", PAPER, "--q", "pi/2 0 0 0 0 0", "--format", "json").out)
    assert np.allclose(a["tool"]["R6"], b["tool"]["R6"], atol=1e-12)


def test_fk_all_frames() -> None:
    data = json.loads(run_cli("fk", PAPER, "--q", "0 0 0 0 0 0", "--all", "--format",
                              "json").out)
    assert list(data["frames"]) == ["base", "R1", "R2", "R3", "R4", "R5", "R6"]


def test_fk_bad_q_is_exit_2() -> None:
    result = run_cli("fk", PAPER, "--q", "0 0 0")
    assert result.code == 2 and "6 joint values" in result.err
    result = run_cli("fk", PAPER, "--q", "0 0 0 0 0 cos(1)")
    assert result.code == 2 and "not a number" in result.err


def test_fk_tree_prints_every_end_effector() -> None:
    result = run_cli("fk", str(EXAMPLES / "torso-two-arms.yaml"), "--q", "0 0 0 0 0 0 0")
    assert result.code == 0, result.err
    assert "tool pose of R4" in result.out and "tool pose of R7" in result.out


def test_dh_styles() -> None:
    text = run_cli("dh", PAPER).out
    assert "alpha_{i-1}" in text
    csv = run_cli("dh", PAPER, "--style", "csv").out
    assert csv.splitlines()[0].count(",") >= 4
    md = run_cli("dh", PAPER, "--style", "markdown").out
    assert md.startswith("|")
    latex = run_cli("dh", PAPER, "--style", "latex").out
    assert "tabular" in latex
    data = json.loads(run_cli("dh", PAPER, "--format", "json").out)
    assert len(data["rows"]) == 6


def _chain_file(tmp_path: Path, family: str, n: int) -> str:
    import yaml

    from tests.symbolic.chains import chain_mapping

    path = tmp_path / f"{family}-{n}.yaml"
    path.write_text(yaml.safe_dump(chain_mapping(family, n), allow_unicode=True),
                    encoding="utf-8")
    return str(path)


def test_model_of_a_long_chain_gives_T_as_factors(tmp_path: Path) -> None:
    result = run_cli("model", _chain_file(tmp_path, "side", 24), "--no-progress")
    assert result.code == 0, result.err
    out = result.out
    assert out.index("A_24 (R24) =") < out.index("T = A_1 ⋯ A_24 = F_1 · F_2 · F_3 · F_4")
    assert "F_1 = A_1 · ⋯ · A_7, entry by entry:" in out and "F_4[3,4] = " in out
    assert "home pose (q = 0):" in out


def test_model_expanded_refuses_a_T_too_big_to_write_out(tmp_path: Path) -> None:
    result = run_cli("model", _chain_file(tmp_path, "side", 24), "--expanded")
    assert result.code == 2 and "terms" in result.err and "factored form" in result.err
    result = run_cli("model", _chain_file(tmp_path, "side", 9), "--expanded", "--progress")
    assert result.code == 0, result.err
    assert "T = A_1 ⋯ A_9, entry by entry:" in result.out


def test_model_json_gives_T_or_its_factors(tmp_path: Path) -> None:
    paper = json.loads(run_cli("model", PAPER, "--format", "json").out)["end_effectors"][0]
    assert len(paper["T_factors"]) == 1 and paper["T_factors"][0]["matrix"] == paper["T"]
    data = json.loads(run_cli("model", _chain_file(tmp_path, "side", 24), "--format",
                              "json").out)["end_effectors"][0]
    assert data["T"] is None
    assert [(f["first"], f["last"]) for f in data["T_factors"]] == [(1, 7), (8, 14), (15, 21),
                                                                    (22, 24)]


def test_model_writes_the_A_i_before_T_is_computed(monkeypatch: pytest.MonkeyPatch) -> None:
    import io

    from acdm.cli.main import main
    from acdm.symbolic import model as model_module

    out = io.StringIO()
    seen: list[str] = []
    real = model_module.factor_product

    def spy(*args: Any, **kwargs: Any) -> Any:
        seen.append(out.getvalue())
        return real(*args, **kwargs)

    monkeypatch.setattr(model_module, "factor_product", spy)
    code = main(["model", PAPER], stdin=io.StringIO(), stdout=out, stderr=io.StringIO())
    assert code == 0 and len(seen) == 1
    assert "A_6 (R6) =" in seen[0] and "T = A_1" not in seen[0]
    assert "T = A_1 ⋯ A_6, entry by entry:" in out.getvalue()


def test_model_json_gives_numbers_with_units_in_the_keys() -> None:
    import json

    data = json.loads(run_cli("model", "examples/paper-6dof.yaml", "--format", "json").out)
    first = data["modules"][0]
    assert first["mass_kg"] == 13.0 and first["type"] == "Type1"
    (joint,) = first["joints"]
    assert joint == {"name": "R1", "kind": "R", "rated_Nm": 580.0, "peak_Nm": 1300.0,
                     "max_speed_rad_s": pytest.approx(35 * 2 * 3.141592653589793 / 60),
                     "lower_rad": pytest.approx(-2 * 3.141592653589793),
                     "upper_rad": pytest.approx(2 * 3.141592653589793), "known": True}
    improv = json.loads(run_cli("model", "examples/improv-6dof.yaml", "--format", "json").out)
    pb = next(m for m in improv["modules"] if m["instance"] == "N2")
    assert [j["name"] for j in pb["joints"]] == ["N2.1", "N2.2"]
    assert all(j["rated_Nm"] is None and j["peak_Nm"] > 0 for j in pb["joints"])
