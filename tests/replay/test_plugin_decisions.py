"""A plug-in's decisions in the replay: the plug-in says how its decision record is
drawn (``Strategy.replay_view``), the replay finds it by the name the log gives it
and turns its view into the world frame, and the viewer draws it without knowing
the strategy. The plug-in is a file beside the match config, named ``aimer.py:Aimer``
as a user would."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from gsscli.replay import build_replay, encode_replay
from gsscli.sim import load_match_config, play_match
from gsscli.sim.log import JsonlWriter, read_log
from tests.replay import test_browser as tb

ROOT = Path(__file__).resolve().parents[2]

PLUGIN = '''
import math

from gsscli.strategies import Action, Strategy, StrategyParams

HEADINGS = (-0.5, 0.0, 0.5)


class Aimer(Strategy):
    """Turn to one of three headings and kick forward; the one nearest the goal wins."""

    class Params(StrategyParams):
        pass

    def decide(self, view, rng, *, record=False):
        bx, by = float(view.ball[0]), float(view.ball[1])
        to_goal = math.atan2(-by, self.team.field.half_length - bx)
        reach = self.team.kicks.kicks[0].mu_r  # forward, mu_theta 0
        options = [[bx + reach * math.cos(h), by + reach * math.sin(h),
                    0.5 + 0.5 * math.cos(h - to_goal)] for h in HEADINGS]
        best = max(range(3), key=lambda k: options[k][2])
        rot = HEADINGS[best] - float(view.own[view.holder][2])
        info = None
        if record:
            info = {"type": "aimer", "ball": [bx, by], "options": options, "best": best}
        return Action((0.0, 0.0), rot, "forward", target=tuple(options[best][:2]), info=info)

    @classmethod
    def replay_view(cls, record, kicks=None):
        options, best = record["options"], record["best"]
        return {
            "ball": record["ball"],
            "layers": [{"kind": "points", "x": [o[0] for o in options],
                        "y": [o[1] for o in options], "values": [o[2] for o in options]}],
            "chosen": options[best][:2],
            "value": options[best][2],
            "legend": {"label": "aimer score", "range": [0.0, 1.0]},
            "facts": [("aimed at", f"option {best} of {len(options)}")],
            "notes": ["Three headings, the nearest to the goal wins."],
        }
'''


@pytest.fixture(scope="module")
def plugin_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A short match, the plug-in against greedy, decisions logged to a file beside the
    config and the plug-in."""
    tmp = tmp_path_factory.mktemp("plugin")
    (tmp / "aimer.py").write_text(PLUGIN, encoding="utf-8")
    data = yaml.safe_load((ROOT / "configs" / "match.yaml").read_text(encoding="utf-8"))
    data["teams"][0].update(name="Aimer", strategy="aimer.py:Aimer")
    data["half_length_s"] = 40.0
    (tmp / "match.yaml").write_text(yaml.safe_dump(data), encoding="utf-8")
    path = tmp / "match.jsonl"
    writer = JsonlWriter(path)
    try:
        play_match(load_match_config(tmp / "match.yaml"), 4, log=writer, record_decisions=True)
    finally:
        writer.close()
    return path


def _document(html: Path) -> Any:
    m = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>',
                  html.read_text(encoding="utf-8"), re.S)
    assert m is not None
    return json.loads(m.group(1))


def _aimer_kicks(doc: Any) -> list[dict[str, Any]]:
    return [e for e in doc["events"] if e["type"] == "kick" and e["team"] == 0]


def test_a_plugins_decisions_are_drawn_as_it_says_in_the_world_frame(
    plugin_log: Path, tmp_path: Path
) -> None:
    doc = _document(build_replay(plugin_log, tmp_path / "r.html"))
    kicks = _aimer_kicks(doc)
    halves = {e["t"] >= 40.0 for e in kicks}
    assert len(kicks) >= 4 and halves == {False, True}  # both ends: turned and not
    _, records = read_log(plugin_log)
    logged = [r for r in records if r["type"] == "kick" and r["team_index"] == 0]
    assert len(logged) == len(kicks)
    for e, rec in zip(kicks, logged, strict=True):
        d, info = e["decision"], rec["decision"]
        assert d["type"] == "aimer" and not d.get("unreadable"), d
        # The view's points, in the world frame (the simulator's target is): its chosen
        # one is the kick's target.
        assert d["chosen"] == pytest.approx(e["target"], abs=1e-3)
        half = [h for h in doc["halves"] if h["t"] <= e["t"]][-1]
        s = 1.0 if half["attacks_plus"] == 0 else -1.0
        dots = d["layers"][0]
        assert dots["kind"] == "points"
        assert dots["x_mm"] == [round(1000 * s * o[0]) for o in info["options"]]
        assert dots["y_mm"] == [round(1000 * s * o[1]) for o in info["options"]]
        assert dots["values"] == [round(1000 * o[2]) for o in info["options"]]
        assert d["facts"] == [["aimed at", f"option {info['best']} of 3"]]
        assert d["legend"] == {"label": "aimer score", "range": [0.0, 1.0]}


def test_a_plugin_the_replay_cannot_find_shows_targets_and_one_given_draws(
    plugin_log: Path,
) -> None:
    header, records = read_log(plugin_log)
    records = list(records)
    # In memory, with no folder to look in, the file reference does not resolve ...
    lost = _aimer_kicks(encode_replay(header, records))
    assert lost and all(e["decision"] == {"type": "aimer"} for e in lost)
    # ... unless the caller hands over the class.
    from gsscli.strategies import get_strategy

    cls = get_strategy("aimer.py:Aimer", base_dir=plugin_log.parent)
    found = _aimer_kicks(encode_replay(header, records, strategies={"Aimer": cls}))
    assert found and all(e["decision"]["layers"] for e in found)


def test_gss_match_replay_draws_a_plugins_decisions(plugin_log: Path, tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    """``gss match --replay`` run from another folder than the config's: the match
    hands its strategy classes to the replay."""
    from typer.testing import CliRunner

    from gsscli.cli import app

    monkeypatch.chdir(tmp_path)
    out = tmp_path / "m.html"
    res = CliRunner().invoke(app, ["match", str(plugin_log.parent / "match.yaml"),
                                   "--seed", "4", "--replay", str(out)])
    assert res.exit_code == 0, res.output
    kicks = _aimer_kicks(_document(out))
    assert kicks and all(e["decision"]["type"] == "aimer" and e["decision"]["layers"]
                         for e in kicks)


browser = tb.browser
artefacts = tb.artefacts


@pytest.mark.slow
def test_the_viewer_draws_a_plugins_view(browser: tb.Browser, plugin_log: Path,
                                         artefacts: Path, tmp_path: Path) -> None:
    out = build_replay(plugin_log, tmp_path / "plugin.html")
    b = browser
    b.open(out.as_uri())
    k = tb._kick_index(b, "aimer")
    b.click(f"#events li[data-k='{k}']")
    s = b.state()
    assert s["overlay"] == k and s["overlayType"] == "aimer", s
    panel = b.js("document.getElementById('decision').innerText")
    assert "aimed at" in panel and "nearest to the goal" in panel, panel
    assert not b.js("document.getElementById('legend').hidden")
    assert b.js("document.getElementById('legend-label').textContent") == "aimer score"
    # A point that was not chosen is drawn in its value's colour.
    d = b.js(f"window.gssReplay.events[{k}].decision")
    dots = d["layers"][0]
    q = next(q for q in range(3) if [dots["x_mm"][q] / 1000, dots["y_mm"][q] / 1000] !=
             pytest.approx(d["chosen"], abs=1e-3))
    colour = b.js(f"""(() => {{
        const v = window.gssReplay.view(), c = document.getElementById('field');
        const r = c.width / parseFloat(c.style.width);
        const x = (v.ox + {dots['x_mm'][q] / 1000} * v.scale) * r;
        const y = (v.oy - {dots['y_mm'][q] / 1000} * v.scale) * r;
        return Array.from(c.getContext('2d').getImageData(Math.round(x), Math.round(y),
                                                           1, 1).data.slice(0, 3));
    }})()""")
    # viridis at the value (0..1 scale), as the viewer interpolates it
    stops = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
             [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]]
    u = min(max(dots["values"][q] / 1000, 0.0), 1.0) * 8
    i = min(int(u), 7)
    want = [a + (u - i) * (c - a) for a, c in zip(stops[i], stops[i + 1], strict=True)]
    assert all(abs(g - w) <= 40 for g, w in zip(colour, want, strict=True)), (colour, want)
    b.screenshot(artefacts / "replay_plugin_kick.png")
    assert b.script_errors() == [] and s["errors"] == []
