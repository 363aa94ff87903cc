"""The HTML replay in a real browser: headless Chromium, driven over the DevTools
protocol through a pipe (``--remote-debugging-pipe``: NUL-terminated JSON on fds 3
and 4, so no client library and no network port).

The test plays a replay of a real (short) simulated match, clicks the controls with
real mouse events, checks that the page raised no script error and loaded nothing
but itself, and saves screenshots to ``$GSS_ARTEFACT_DIR`` (default: pytest's tmp
dir) — look at them. Skipped, with the reason, when no Chromium is installed
(``apt-get install chromium``), except under CI (``CI=true``), where ``.ci/run``
installs it and its absence fails the test.
"""

from __future__ import annotations

import base64
import json
import math
import os
import select
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

from gsscli.replay import build_replay
from gsscli.sim import load_match_config, play_match
from gsscli.sim.log import MemoryLog

ROOT = Path(__file__).resolve().parents[2]
WIDTH, HEIGHT = 1400, 900
TIMEOUT_S = 30.0

pytestmark = pytest.mark.slow


def _chromium() -> str | None:
    for name in (os.environ.get("GSS_CHROMIUM"), "chromium", "chromium-browser",
                 "google-chrome", "google-chrome-stable"):
        if name and (path := shutil.which(name)):
            return path
    return None


class Browser:
    """A headless Chromium and one page, spoken to over the DevTools pipe."""

    def __init__(self, exe: str, profile: Path) -> None:
        to_browser, self._w = os.pipe()
        self._r, from_browser = os.pipe()
        # Move our ends away from 3 and 4, where the browser expects its pipe.
        fds = [os.dup(fd) for fd in (to_browser, from_browser)]
        os.close(to_browser)
        os.close(from_browser)

        def child_fds() -> None:
            os.dup2(fds[0], 3)
            os.dup2(fds[1], 4)

        args = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--disable-extensions",
                "--remote-debugging-pipe", f"--user-data-dir={profile}",
                f"--window-size={WIDTH},{HEIGHT}", "about:blank"]
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, close_fds=False,
                                     preexec_fn=child_fds)  # pytest runs tests in one thread
        for fd in fds:
            os.close(fd)
        self._buf = b""
        self._id = 0
        self.events: list[dict[str, Any]] = []
        self.session: str | None = None
        target = self.call("Target.createTarget", {"url": "about:blank"}, browser=True)
        att = self.call("Target.attachToTarget", {"targetId": target["targetId"],
                                                  "flatten": True}, browser=True)
        self.session = att["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(f"{domain}.enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False})

    # ---- the protocol ----------------------------------------------------------------
    def _read(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._r], [], [], left)[0]:
                raise TimeoutError("no answer from the browser")
            chunk = os.read(self._r, 1 << 20)
            if not chunk:
                raise RuntimeError("the browser closed its pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)  # type: ignore[no-any-return]

    def call(self, method: str, params: dict[str, Any] | None = None,
             browser: bool = False) -> dict[str, Any]:
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if not browser and self.session is not None:
            msg["sessionId"] = self.session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})  # type: ignore[no-any-return]
            self.events.append(reply)

    def wait_event(self, method: str) -> dict[str, Any]:
        deadline = time.monotonic() + TIMEOUT_S
        for ev in self.events:
            if ev.get("method") == method:
                return ev
        while True:
            ev = self._read(deadline)
            self.events.append(ev)
            if ev.get("method") == method:
                return ev

    def pump(self, seconds: float) -> None:
        """Let the page run for a while (real time), collecting its events."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            if select.select([self._r], [], [], left)[0]:
                self.events.append(self._read(time.monotonic() + TIMEOUT_S))

    def wait_state(self, ready: Callable[[dict[str, Any]], bool], what: str) -> dict[str, Any]:
        """The player's state once ``ready(state)`` holds, however long the page takes
        on a busy machine: nothing is asserted about speed. ``TIMEOUT_S`` only stops a
        page that never gets there (a failure: ``what`` did not happen)."""
        deadline = time.monotonic() + TIMEOUT_S
        while not ready(s := self.state()):
            if time.monotonic() > deadline:
                raise AssertionError(f"{what} did not happen; state {s}")
            self.pump(0.05)
        return s

    # ---- the page --------------------------------------------------------------------
    def open(self, url: str) -> None:
        self.events.clear()
        self.call("Page.navigate", {"url": url})
        self.wait_event("Page.loadEventFired")

    def js(self, expression: str) -> Any:
        res = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                             "awaitPromise": True})
        if "exceptionDetails" in res:
            raise AssertionError(f"{expression}: {res['exceptionDetails']}")
        return res["result"].get("value")

    def click(self, selector: str) -> None:
        """A real mouse click at the middle of the element (scrolled into view)."""
        box = self.js(f"""(() => {{ const e = document.querySelector({json.dumps(selector)});
            e.scrollIntoView({{block: 'center'}}); const r = e.getBoundingClientRect();
            return [r.left + r.width / 2, r.top + r.height / 2]; }})()""")
        self.click_at(box[0], box[1])

    def click_at(self, x: float, y: float) -> None:
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y,
                                                   "button": "left", "clickCount": 1})

    def key(self, key: str, code: str) -> None:
        for kind in ("keyDown", "keyUp"):
            self.call("Input.dispatchKeyEvent", {"type": kind, "key": key, "code": code,
                                                 "windowsVirtualKeyCode": 32 if key == " " else 0,
                                                 "text": key if kind == "keyDown" else ""})

    def state(self) -> dict[str, Any]:
        return self.js("window.gssReplay.state()")  # type: ignore[no-any-return]

    def screenshot(self, path: Path) -> Path:
        data = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        path.write_bytes(base64.b64decode(data))
        return path

    def script_errors(self) -> list[str]:
        out = []
        for ev in self.events:
            m, p = ev.get("method"), ev.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append(str(d.get("exception", {}).get("description") or d.get("text")))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(" ".join(str(a.get("value", a.get("description")))
                                    for a in p.get("args", [])))
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append(p["entry"].get("text", ""))
        return out

    def requested(self) -> list[str]:
        return [ev["params"]["request"]["url"] for ev in self.events
                if ev.get("method") == "Network.requestWillBeSent"]

    def close(self) -> None:
        try:
            self.call("Browser.close", browser=True)
            self.proc.wait(timeout=10)
        except Exception:  # shut it down, whatever state it is in
            self.proc.kill()
            self.proc.wait()
        finally:
            os.close(self._w)
            os.close(self._r)


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    exe = _chromium()
    if exe is None:
        reason = "no Chromium found (install Debian's `chromium`, or set GSS_CHROMIUM)"
        if os.environ.get("CI") == "true":  # CI installs it: a skip there would hide a gap
            pytest.fail(reason)
        pytest.skip(reason)
    with tempfile.TemporaryDirectory(prefix="gss-chromium-") as profile:
        b = Browser(exe, Path(profile))
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="module")
def artefacts(tmp_path_factory: pytest.TempPathFactory) -> Path:
    env = os.environ.get("GSS_ARTEFACT_DIR")
    d = Path(env) if env else tmp_path_factory.mktemp("screenshots")
    d.mkdir(parents=True, exist_ok=True)
    return d


def _short_match(tmp: Path, team_b: str) -> Any:
    """The shipped match with 60 s halves and team B playing ``team_b``."""
    data = yaml.safe_load((ROOT / "configs" / "match.yaml").read_text(encoding="utf-8"))
    data["teams"][1]["strategy"] = team_b
    data["teams"][1]["name"] = {"mc-priority": "MC"}.get(team_b, data["teams"][1]["name"])
    data["half_length_s"] = 60.0
    path = tmp / "match.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return load_match_config(path)


@pytest.fixture(scope="module")
def replay(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A replay of a short match, GSS against mc-priority, decisions recorded; one
    mc-priority kick's decision is swapped for one of a type the viewer does not know."""
    tmp = tmp_path_factory.mktemp("replay")
    cfg = _short_match(tmp, "mc-priority")
    log = MemoryLog()
    play_match(cfg, 3, log=log, record_decisions=True)
    mc = [r for r in log.records if r["type"] == "kick" and r["team_index"] == 1]
    assert len(mc) >= 2, "the short match should have kicks by both teams"
    mc[-1]["decision"] = {"type": "something-new", "whatever": [1, 2, 3]}
    return build_replay(log.records, tmp / "match.html")


def _kick_index(b: Browser, decision_type: str) -> int:
    k = b.js(f"""window.gssReplay.events.findIndex(e => e.type === 'kick' &&
               (e.decision || {{}}).type === {json.dumps(decision_type)})""")
    assert isinstance(k, int) and k >= 0, f"no kick with a {decision_type} decision"
    return k


def test_replay_plays_scrubs_and_explains_kicks(browser: Browser, replay: Path,
                                                artefacts: Path) -> None:
    b = browser
    b.open(replay.as_uri())
    s = b.state()
    assert s["n"] > 500 and s["events"] > 20 and not s["playing"]
    assert b.js("document.getElementById('events').children.length") == s["events"]
    b.screenshot(artefacts / "replay_start.png")

    # Play at 4×, with the mouse on the button: the clock runs forwards until paused.
    b.js("document.getElementById('speed').value = '4';"
         "document.getElementById('speed').dispatchEvent(new Event('change'))")
    assert b.state()["speed"] == 4
    b.click("#play")
    assert b.state()["playing"]
    s = b.wait_state(lambda s: s["time"] > 1.0, "playing past 1 s of match time")
    assert s["playing"] and s["idx"] > 0, s
    b.screenshot(artefacts / "replay_playing.png")
    b.key(" ", "Space")  # pause from the keyboard
    s = b.state()
    assert not s["playing"]
    b.pump(0.2)
    assert b.state()["time"] == s["time"], "a paused replay must not move"

    # The scrubber: a click at 3/4 of its width seeks to about 3/4 of the match.
    box = b.js("(() => { const r = document.getElementById('scrub').getBoundingClientRect();"
               " return [r.left, r.top + r.height / 2, r.width]; })()")
    b.click_at(box[0] + 0.75 * box[2], box[1])
    s = b.state()
    assert 0.6 * s["duration"] < s["time"] < 0.9 * s["duration"], s
    clock = b.js("document.getElementById('clock').textContent")
    assert clock.startswith(str(int(s["time"] // 60)) + ":")

    # The event list: clicking a goal jumps to it, and the score shows it.
    goal = b.js("window.gssReplay.events.findIndex(e => e.type === 'goal')")
    if goal >= 0:
        b.click(f"#events li[data-k='{goal}']")
        s = b.state()
        ev = b.js(f"window.gssReplay.events[{goal}]")
        assert s["event"] == goal and s["idx"] == ev["i"]
        assert s["score"] == ev["score"]
        assert b.js("document.getElementById('score').textContent") == \
            f"{ev['score'][0]} – {ev['score'][1]}"

    # A GSS kick: its decision map is drawn and explained.
    k = _kick_index(b, "gss")
    b.click(f"#events li[data-k='{k}']")
    s = b.state()
    assert s["event"] == k and s["overlay"] == k and s["overlayType"] == "gss", s
    panel = b.js("document.getElementById('decision').innerText")
    assert "chosen π̂" in panel and "outcome" in panel, panel
    assert not b.js("document.getElementById('legend').hidden")
    assert b.js(f"document.querySelector(\"#events li[data-k='{k}']\")"
                ".classList.contains('selected')")
    b.screenshot(artefacts / "replay_gss_kick.png")
    # Hovering the map reads π̂ of the point under the mouse.
    ev = b.js(f"window.gssReplay.events[{k}]")
    box = b.js("(() => { const r = document.getElementById('field').getBoundingClientRect();"
               " return [r.left, r.top]; })()")
    view = b.js("window.gssReplay.view()")
    grid = ev["decision"]["layers"][0]
    r0, h0 = grid["radii_mm"][3] / 1000, grid["headings_mrad"][5] / 1000
    wx, wy = grid["centre"][0] + r0 * math.cos(h0), grid["centre"][1] + r0 * math.sin(h0)
    b.call("Input.dispatchMouseEvent", {"type": "mouseMoved",
                                        "x": box[0] + view["ox"] + wx * view["scale"],
                                        "y": box[1] + view["oy"] - wy * view["scale"]})
    tip = b.js("document.getElementById('hover').hidden ? '' : "
               "document.getElementById('hover').textContent")
    assert "π̂ =" in tip or "infeasible" in tip, tip

    # Next / previous event buttons step through the list.
    b.click("#next")
    assert b.state()["event"] == k + 1 or b.state()["event"] > k
    b.click("#prev")
    assert b.state()["event"] == k

    # An mc-priority kick shows its candidates; an unknown type just its target.
    k = _kick_index(b, "mc-priority")
    b.click(f"#events li[data-k='{k}']")
    s = b.state()
    assert s["overlayType"] == "mc-priority", s
    panel = b.js("document.getElementById('decision').innerText")
    assert "shoot" in panel and "self-pass" in panel and "objective" in panel, panel
    assert not b.js("document.getElementById('legend').hidden")
    b.screenshot(artefacts / "replay_mc_priority_kick.png")
    k = _kick_index(b, "something-new")
    b.click(f"#events li[data-k='{k}']")
    assert b.state()["overlayType"] == "something-new"
    assert "target" in b.js("document.getElementById('decision').innerText")

    # Pause at kicks: playing stops on the first kick and shows its map.
    b.js("window.gssReplay.seek(0)")
    b.click("#autopause")
    b.click("#play")
    s = b.wait_state(lambda s: not s["playing"], "stopping at a kick")
    first = b.js("window.gssReplay.events.findIndex(e => e.type === 'kick' && e.t > 0)")
    assert s["event"] == first and s["overlay"] == first, s
    assert s["idx"] == b.js(f"window.gssReplay.events[{first}].i"), s

    assert b.script_errors() == [] and s["errors"] == []
    assert all(u.startswith(("file://", "data:", "about:")) for u in b.requested()), \
        b.requested()


def test_a_bare_log_replays_too(browser: Browser, artefacts: Path, tmp_path: Path) -> None:
    """No frames (events only), no decision data, one kick's data unreadable."""
    data = yaml.safe_load((ROOT / "configs" / "match.yaml").read_text(encoding="utf-8"))
    data.update(half_length_s=30.0, log={"frame_interval_s": 0})
    path = tmp_path / "match.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    log = MemoryLog()
    play_match(load_match_config(path), 2, log=log)
    kicks = [r for r in log.records if r["type"] == "kick"]
    assert kicks and all("decision" not in r for r in kicks)
    assert not any(r["type"] == "frame" for r in log.records)
    kicks[0]["decision"] = {"type": "gss", "radii": "garbled"}
    out = build_replay(log.records, tmp_path / "bare.html")
    browser.open(out.as_uri())
    for k, expect in ((_kick_index(browser, "gss"), "could not be read"),
                      (browser.js("window.gssReplay.events.findIndex((e, i) => i > 3 && "
                                  "e.type === 'kick' && !e.decision)"), "No decision data")):
        browser.click(f"#events li[data-k='{k}']")
        assert expect in browser.js("document.getElementById('decision').innerText")
    browser.click("#play")
    assert browser.state()["playing"]
    browser.wait_state(lambda s: s["time"] > 0.0, "the clock moving")
    browser.screenshot(artefacts / "replay_bare_log.png")
    assert browser.script_errors() == [] and browser.state()["errors"] == []


def test_full_match_replay_opens(browser: Browser, artefacts: Path,
                                 tmp_path: Path) -> None:
    """A whole shipped match (2 × 600 s, decisions recorded) stays small and opens."""
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    log = MemoryLog()
    play_match(cfg, log=log, record_decisions=True)
    out = build_replay(log.records, tmp_path / "full.html")
    assert out.stat().st_size < 5_000_000
    browser.open(out.as_uri())
    s = browser.state()
    assert s["duration"] == pytest.approx(1200.0)
    browser.js("window.gssReplay.seek(900)")
    assert browser.state()["time"] == pytest.approx(900.0)
    browser.screenshot(artefacts / "replay_full_match.png")
    # A greedy kick (its decision data are just a target) shows its target.
    k = _kick_index(browser, "greedy")
    browser.click(f"#events li[data-k='{k}']")
    assert browser.state()["overlayType"] == "greedy"
    assert "target" in browser.js("document.getElementById('decision').innerText")
    browser.screenshot(artefacts / "replay_greedy_kick.png")
    assert browser.script_errors() == []
