"""CLI consistency (issue 15): score --plot (--heatmap alias) and picture lines, several
files for score/decide, strategies FILE.py:Class, gss schema, report/replay --match."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from gsscli.cli import app

ROOT = Path(__file__).resolve().parents[2]
SIT = ROOT / "configs" / "situations"
runner = CliRunner()


def _png(path: Path) -> None:
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("flag", ["--plot", "--heatmap"])
def test_score_plot_and_its_old_name_write_the_heatmap(tmp_path, flag):
    out = tmp_path / "h.png"
    res = runner.invoke(app, ["score", str(SIT / "open_goal.yaml"), flag, str(out)])
    assert res.exit_code == 0, res.output
    _png(out)
    assert f"picture: {out}" in res.stdout


def test_score_and_decide_take_several_files(tmp_path):
    files = [str(SIT / "open_goal.yaml"), str(SIT / "fig2b_leading_pass.yaml")]
    for cmd in ("score", "decide"):
        one = [json.loads(runner.invoke(app, [cmd, f, "--json"]).stdout) for f in files]
        res = runner.invoke(app, [cmd, *files, "--json", "--plot", str(tmp_path / f"{cmd}.png")])
        assert res.exit_code == 0, res.output
        both = json.loads(res.stdout)
        assert [b.pop("file") for b in both] == files
        assert both == one
        for f in files:  # one picture a file, each announced (on stderr beside JSON)
            pic = tmp_path / f"{cmd}-{Path(f).stem}.png"
            _png(pic)
            assert f"picture: {pic}" in res.stderr
        text = runner.invoke(app, [cmd, *files])
        assert text.exit_code == 0 and text.stdout.count("GSS") >= 2


def test_strategies_shows_a_file_plugins_parameters():
    ref = str(ROOT / "examples" / "plugin_helpers.py") + ":LeadingPass"
    res = runner.invoke(app, ["strategies", ref, "--json"])
    assert res.exit_code == 0, res.output
    (info,) = json.loads(res.stdout)
    params = {p["name"]: p for p in info["params"]}
    assert set(params) == {"kick", "lead_m", "min_gain", "max_walk_m"}
    assert params["lead_m"]["default"] == 0.3 and "≤ 2" in params["lead_m"]["bounds"]
    res = runner.invoke(app, ["strategies", "no_such_file.py:X"])
    assert res.exit_code == 2 and "no such file" in res.stderr


def _schema(kind: str) -> dict:
    res = runner.invoke(app, ["schema", kind])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


@pytest.mark.parametrize(("kind", "files"), [
    ("match", ["configs/match.yaml", "examples/plugin_match.yaml",
               "examples/plugin_helpers_match.yaml"]),
    ("tournament", ["tournaments/ci-regression.yaml", "tournaments/paper-table1.yaml",
                    "tournaments/ladder.yaml"]),
    ("situation", [str(p.relative_to(ROOT)) for p in sorted(SIT.glob("*.yaml"))]),
    ("kicks", ["kick_tables/aibo_ers7.yaml"]),
])
def test_schema_validates_the_shipped_configs(kind, files):
    jsonschema = pytest.importorskip("jsonschema")
    schema = _schema(kind)
    jsonschema.Draft202012Validator.check_schema(schema)
    for f in files:
        jsonschema.validate(yaml.safe_load((ROOT / f).read_text()), schema)


def test_schema_refuses_what_the_loader_refuses():
    jsonschema = pytest.importorskip("jsonschema")
    schema = _schema("match")
    good = yaml.safe_load((ROOT / "configs" / "match.yaml").read_text())
    for path, value in ((("half_length_s",), -1), (("teams", 0, "strategy"),
                                                    {"strategy": "gss", "shoot_margin": "x"}),
                        (("colour_of_the_sky",), 1), (("teams", 1, "kicks"), 3)):
        bad = json.loads(json.dumps(good))
        node = bad
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)


def _descriptions(node, found):
    if isinstance(node, dict):
        for name, prop in (node.get("properties") or {}).items():
            found.append((name, prop.get("description", "")))
        for v in node.values():
            _descriptions(v, found)
    elif isinstance(node, list):
        for v in node:
            _descriptions(v, found)
    return found


@pytest.mark.parametrize("kind", ["match", "tournament", "situation", "score-output",
                                  "decide-output", "match-output"])
def test_every_schema_description_ends_with_its_unit(kind):
    found = _descriptions(_schema(kind), [])
    assert found
    for name, text in found:
        assert re.search(r"\[[^\]]+\]$", text), (name, text)
    units = dict(found)
    if kind == "decide-output":
        assert units["rotation"].endswith("[rad]") and units["target"].endswith("[m]")
    if kind == "match":
        assert units["half_length_s"].endswith("[s]")
        assert units["mu_theta_deg"].endswith("[degrees]")


def test_output_schemas_describe_the_outputs(tmp_path):
    jsonschema = pytest.importorskip("jsonschema")
    sit = str(SIT / "fig2a_out_of_field.yaml")
    cfg = tmp_path / "m.yaml"
    cfg.write_text("teams:\n  - {name: A, strategy: gss}\n  - {name: B, strategy: greedy}\n"
                   "half_length_s: 20\n")
    for kind, args in (("score-output", ["score", sit]), ("decide-output", ["decide", sit]),
                       ("match-output", ["match", str(cfg)])):
        out = json.loads(runner.invoke(app, [*args, "--json"]).stdout)
        jsonschema.validate(out, _schema(kind))
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate({**out, "surprise": 1}, _schema(kind))


def test_schema_of_an_unknown_kind_is_refused():
    res = runner.invoke(app, ["schema", "nope"])
    assert res.exit_code == 2 and "match-output" in res.stderr


def test_report_and_replay_one_match_of_a_folder(tmp_path):
    cfg = tmp_path / "t.yaml"
    cfg.write_text("teams:\n  - {name: GSS, strategy: gss}\n  - {name: Greedy, strategy: "
                   "greedy}\npairings: [[GSS, Greedy]]\nmatches: 2\nmatch: {half_length_s: 20}\n")
    out = tmp_path / "out"
    assert runner.invoke(app, ["tournament", str(cfg), "--out", str(out), "--workers", "1",
                               "--json"]).exit_code == 0
    rec = json.loads((out / "results.jsonl").read_text().splitlines()[1])
    res = runner.invoke(app, ["report", str(out), "--match", "1", "--format", "json"])
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["result"] == rec and info["seed"] == rec["seed"] and info["log"] is None
    table = runner.invoke(app, ["report", str(out), "--match", "1"])
    assert table.exit_code == 0 and f"seed {rec['seed']}" in table.stdout
    assert "holding calls" in table.stdout
    html = tmp_path / "m.html"
    res = runner.invoke(app, ["replay", str(out), "--match", "1", "-o", str(html)])
    assert res.exit_code == 0, res.output
    assert "re-played" in res.stdout and html.stat().st_size > 1000
    res = runner.invoke(app, ["replay", str(out), "-o", str(html)])
    assert res.exit_code == 2 and "--match" in res.stderr
    assert runner.invoke(app, ["report", str(out), "--match", "2"]).exit_code == 2
