"""``foonlogic explore``: the server, its JSON API, and the page in a real browser.

One server runs for the module, started as a user starts it
(``foonlogic explore --port 0``) on the bundled examples, the FOON-111
sample corpus and a FOON whose labels hold quotes and HTML; the browser
tests drive Debian's Chromium with Playwright.  They skip only when CI is
unset and Chromium is missing: CI runs them.
"""

from __future__ import annotations

import functools
import json
import signal
import subprocess
import sys
from pathlib import Path
from urllib.parse import quote

import pytest

from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import Node, State

sys.path.insert(0, str(Path(__file__).resolve().parent))
from explore_support import ROOT, chromium, needs_chromium, request, running_explorer  # noqa: E402

WEIGHTED = EXAMPLES / "weighted"
INJECTION = ROOT / "tests" / "fixtures" / "explore" / "injection.txt"
SCRIPT_LABEL = "<script>window.__pwned=1</script>"
TEA_GOAL = json.loads((WEIGHTED / "tea_goal.json").read_text())
WHIPPED = {
    "label": "whipped cream",
    "states": [{"label": "in", "relative": "bowl"}],
    "ingredients": [],
}


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    """A logs folder with one run recording of the tea, made by ``foonlogic run``."""
    folder = tmp_path_factory.mktemp("logs")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "run",
            "--seed",
            "3",
            "--log",
            str(folder / "tea-run.rrd"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    return folder


@pytest.fixture(scope="module")
def foons(sample_dir):
    return [str(EXAMPLES), str(WEIGHTED), str(sample_dir), str(INJECTION)]


@pytest.fixture(scope="module")
def server(foons, logs):
    with running_explorer("--foon", *foons, "--logs", str(logs)) as running:
        yield running
    assert running.exit_status == 0  # SIGTERM: a clean stop
    assert "stopped (SIGTERM)" in running.last_output


def _json(answer):
    status, ctype, body = answer
    assert "application/json" in ctype, (status, body[:200])
    return status, json.loads(body)


# -- the API -------------------------------------------------------------------------------


def test_summary_lists_sources_kitchens_and_robots(server):
    status, d = _json(server.get("/api/summary"))
    assert status == 200
    assert {"tea_kitchen", "mashed_potato_kitchen"} <= set(d["kitchens"])
    assert "nao" in d["robots"]
    assert set(d["stats"]) == {"1", "2", "3"}
    paths = [s["path"] for s in d["sources"]]
    assert any(p.endswith("0001-whipped_cream.txt") for p in paths)


def test_search_is_by_label_best_first(server):
    status, d = _json(server.get("/api/objects?q=whipped%20cream&level=3"))
    assert status == 200 and d["total"] >= 2
    first = d["objects"][0]
    assert first["label"] == "whipped cream"  # exact label before 'bowl [...]'
    assert first["foon"][0] == "O\twhipped cream"
    status, d1 = _json(server.get("/api/objects?q=whipped%20cream&level=1"))
    assert [o["text"] for o in d1["objects"]][:1] == ["whipped cream"]


@functools.cache
def _units(foons: tuple[str, ...], level: int):
    with KnowledgeBase(foons) as kb:
        return kb.units(level)


def _expected_neighbourhood(foons, obj: Node, level: int) -> tuple[int, int, int, int]:
    """Units making ``obj``, using it, both (distinct) and the graph's node count.

    Worked out from the Python API alone (``KnowledgeBase.units``), not from the explorer.
    """
    units = _units(tuple(foons), level)
    key = obj.at_level(level)
    made = [u for u in units if key in {n.at_level(level) for n in u.outputs}]
    used = [u for u in units if key in {n.at_level(level) for n in u.inputs}]
    hood = {u.id: u for u in made + used}
    objects = {n.at_level(level) for u in hood.values() for n in (*u.inputs, *u.outputs)}
    return len(made), len(used), len(hood), len(hood) + len(objects)


@pytest.mark.parametrize("level", [1, 3])
def test_neighbourhood_matches_the_knowledge_base(server, foons, level):
    node = Node("whipped cream", (State("in", "bowl"),))
    made, used, _, count = _expected_neighbourhood(foons, node, level)
    status, d = _json(
        server.get(f"/api/neighbourhood?object={quote(json.dumps(WHIPPED))}&level={level}")
    )
    assert status == 200
    assert (len(d["made_by"]), len(d["used_by"]), len(d["graph"]["nodes"])) == (made, used, count)
    status, d2 = _json(server.post("/api/neighbourhood", {"object": WHIPPED, "level": level}))
    assert d2 == d


def test_neighbourhood_limit_keeps_the_totals(server):
    bowl = quote(json.dumps({"label": "bowl"}))
    _, full = _json(server.get(f"/api/neighbourhood?object={bowl}&level=1"))
    status, cut = _json(server.get(f"/api/neighbourhood?object={bowl}&level=1&limit=2"))
    assert status == 200 and full["used_by_total"] > 2
    assert (len(cut["made_by"]), len(cut["used_by"])) == (min(2, full["made_by_total"]), 2)
    assert cut["used_by"] == full["used_by"][:2]
    assert (cut["made_by_total"], cut["used_by_total"]) == (
        full["made_by_total"],
        full["used_by_total"],
    )


def test_unit_has_provenance_with_urls(server):
    _, d = _json(server.get(f"/api/neighbourhood?object={quote(json.dumps(WHIPPED))}"))
    uid = d["made_by"][0]["id"]
    status, u = _json(server.get(f"/api/units/{uid}"))
    assert status == 200 and u["motion"] == d["made_by"][0]["motion"]
    (source,) = [s for s in u["sources"] if s.endswith("0001-whipped_cream.txt")]
    assert any(url.startswith("http") for url in u["source_urls"][source])
    assert all(line > 0 for line in u["source_lines"])


def _cli_json(*args) -> dict:
    proc = subprocess.run(
        [sys.executable, "-m", "foonlogic", *args, "--json"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode in (0, 2), proc.stderr
    return json.loads(proc.stdout)


def test_retrieve_has_the_shape_and_answer_of_the_cli(server, foons):
    body = {"goal": TEA_GOAL, "kitchen_name": "tea_kitchen", "robot": "nao", "human_steps": "auto"}
    status, d = _json(server.post("/api/retrieve", body))
    assert status == 200
    cli = _cli_json(
        "retrieve",
        "--foon",
        *foons,
        "--goal",
        str(WEIGHTED / "tea_goal.json"),
        "--kitchen",
        str(WEIGHTED / "tea_kitchen.json"),
        "--robot",
        "nao",
        "--human-steps",
        "auto",
    )
    assert set(cli) <= set(d)  # the CLI's keys, and more
    assert d["success_probability"] == pytest.approx(cli["success_probability"])
    assert [u["motion"] for u in d["steps"]] == [u["motion"] for u in cli["steps"]]
    assert len(d["steps"]) == 8 and d["human_steps"] == cli["human_steps"]
    assert all(isinstance(s["unit"], int) for s in d["steps"])  # steps carry their unit id
    assert [r["human_steps"] for r in d["table"]] == list(range(len(d["table"])))
    assert all(isinstance(r["steps"], list) for r in d["table"])  # rows are task trees
    assert d["table"][d["human_steps"]]["success_probability"] == pytest.approx(
        d["success_probability"]
    )


def test_retrieve_as_dot_and_svg(server):
    body = {"goal": TEA_GOAL, "kitchen_name": "tea_kitchen", "robot": "nao"}
    status, ctype, dot = server.post("/api/retrieve?format=dot", body)
    assert status == 200 and "graphviz" in ctype
    assert dot.decode().startswith('digraph "task tree"') and dot.decode().count("shape=box") == 8
    status, ctype, svg = server.post("/api/retrieve?format=svg", body)
    assert status == 200 and ctype.startswith("image/svg+xml") and b"<svg" in svg


def test_no_tree_says_what_is_missing(server):
    status, d = _json(
        server.post("/api/retrieve", {"goal": TEA_GOAL, "kitchen_name": "mashed_potato_kitchen"})
    )
    assert status == 200 and d["found"] is False
    assert d["explanation"].startswith("the robot would need: ")
    assert d["missing_alternatives"] and d["steps"] == []


def test_uploaded_kitchen_text(server):
    kitchen = (WEIGHTED / "tea_kitchen.json").read_text()
    status, d = _json(
        server.post("/api/retrieve", {"goal": TEA_GOAL, "kitchen": kitchen, "robot": "nao"})
    )
    assert status == 200 and d["found"] and len(d["steps"]) == 8


MALFORMED = [
    ("POST", "/api/retrieve", b"{not json", 400, "not valid JSON"),
    ("POST", "/api/retrieve", b"[1, 2]", 400, "must be a JSON object"),
    ("POST", "/api/retrieve", b"", 400, "needs a JSON object body"),
    ("POST", "/api/retrieve", b"\xff\xfe", 400, "not UTF-8"),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"kitchen_name": "tea_kitchen"}).encode(),
        400,
        "give the 'goal'",
    ),
    ("POST", "/api/retrieve", json.dumps({"goal": TEA_GOAL}).encode(), 400, "give a 'kitchen'"),
    ("POST", "/api/retrieve", json.dumps({"goal": 5, "kitchen": []}).encode(), 400, "'goal'"),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": [{"states": []}]}).encode(),
        400,
        "kitchen object 1",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": "O\n"}).encode(),
        400,
        "the kitchen",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen_name": "nope"}).encode(),
        404,
        "no kitchen",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": [], "robot": "r2d2"}).encode(),
        404,
        "no robot profile",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": [], "level": 7}).encode(),
        400,
        "'level'",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": [], "human_steps": -1}).encode(),
        400,
        "'human_steps'",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": TEA_GOAL, "kitchen": [], "metod": "x"}).encode(),
        400,
        "unknown field(s) 'metod'",
    ),
    (
        "POST",
        "/api/retrieve",
        json.dumps({"goal": {"label": "unicorn"}, "kitchen": []}).encode(),
        404,
        "unicorn",
    ),
    ("POST", "/api/retrieve?format=pdf", b"{}", 400, "'format'"),
    ("GET", "/api/neighbourhood", None, 400, "give the 'object'"),
    ("GET", "/api/neighbourhood?object=%7Bbad", None, 400, "not valid JSON"),
    ("GET", "/api/neighbourhood?object=" + quote('{"label": "unicorn"}'), None, 404, "no object"),
    (
        "GET",
        "/api/neighbourhood?level=x&object=" + quote(json.dumps(WHIPPED)),
        None,
        400,
        "'level'",
    ),
    ("GET", "/api/objects?limit=0", None, 400, "'limit'"),
    ("GET", "/api/units/abc", None, 400, "whole number"),
    ("GET", "/api/units/999999", None, 404, "no unit"),
    ("GET", "/api/recordings/..%2F..%2Fetc%2Fpasswd", None, 404, "no "),
    ("GET", "/api/recordings/..%2Etea-run.rrd", None, 404, "no recording"),
    ("GET", "/api/recordings/nope.rrd", None, 404, "no recording"),
    ("GET", "/api/nothing", None, 404, "no such page"),
    ("DELETE", "/api/summary", None, 405, "not allowed"),
]


@pytest.mark.parametrize(
    "method, path, body, status, message",
    MALFORMED,
    ids=[f"{m} {p[:40]} {s}" for m, p, _, s, _ in MALFORMED],
)
def test_malformed_requests_get_a_json_error(server, method, path, body, status, message):
    got, ctype, raw = request(
        server.url + path.lstrip("/"),
        data=body,
        method=method,
        headers={"Content-Type": "application/json"} if body else {},
    )
    assert got == status, raw[:300]
    assert "application/json" in ctype
    d = json.loads(raw)
    assert d["status"] == status and message in d["error"], d
    assert "Traceback" not in raw.decode("utf-8", "replace")


def test_too_large_body_is_refused(server):
    # The server answers from the Content-Length header, before reading the
    # body: send the headers and the first bytes, then read the answer (a
    # client that insisted on sending all 3 MB could meet a closed socket).
    import socket
    from urllib.parse import urlsplit

    where = urlsplit(server.url)
    size = 3 * 1024 * 1024
    with socket.create_connection((where.hostname, where.port), timeout=60) as sock:
        sock.sendall(
            (
                f"POST /api/retrieve HTTP/1.1\r\nHost: {where.netloc}\r\n"
                f"Content-Type: application/json\r\nContent-Length: {size}\r\n"
                "Connection: close\r\n\r\n"
            ).encode()
            + b" " * 1024
        )
        answer = b""
        while b"\r\n\r\n" not in answer or not answer.rstrip().endswith(b"}"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            answer += chunk
    head, _, body = answer.partition(b"\r\n\r\n")
    assert head.split()[1] == b"413"
    assert "larger than" in json.loads(body)["error"]


def test_foreign_host_header_is_refused(server):
    got, _, raw = server.get("/api/summary", headers={"Host": "attacker.example:80"})
    assert got == 403 and "not this machine" in json.loads(raw)["error"]


def test_recordings_are_listed_and_read_back(server):
    status, d = _json(server.get("/api/recordings"))
    assert [r["name"] for r in d["recordings"]] == ["tea-run.rrd"]
    status, r = _json(server.get("/api/recordings/tea-run.rrd"))
    assert status == 200 and r["status"] == "done"
    assert len(r["steps"]) == len(r["plan"]["steps"]) == 8


def test_busy_port_is_one_clear_error(server):
    port = server.url.rsplit(":", 1)[1].strip("/")
    proc = subprocess.run(
        [sys.executable, "-m", "foonlogic", "explore", "--port", port],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 1
    assert proc.stderr.strip() == (  # the words of every foonlogic server (serving.py)
        f"foonlogic: error: cannot listen on 127.0.0.1 port {port} (Address already in use); "
        "give another --port, or 0 for a free one"
    )


def test_ctrl_c_stops_cleanly():
    with running_explorer("--foon", str(WEIGHTED / "tea_fig7_1.txt")) as running:
        running.proc.send_signal(signal.SIGINT)
        running.proc.wait(timeout=60)
    assert running.exit_status == 0
    assert "stopped (SIGINT)" in running.last_output


# -- the page in Chromium ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    with chromium() as ctx:
        yield ctx


@pytest.fixture
def page(browser, server):
    """A page of the explorer that records console errors and every request's host."""
    page = browser.new_page()
    page.errors, page.requests = [], []
    page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.on("request", lambda r: page.requests.append(r.url))
    page.goto(server.url, timeout=120_000)
    page.wait_for_selector("body[data-ready='1']", timeout=120_000)
    yield page
    page.close()


def _search(page, text: str):
    page.fill("#search", text)
    page.wait_for_function(
        "t => [...document.querySelectorAll('#results li')].some(li => li.innerText.includes(t))",
        arg=text,
        timeout=60_000,
    )


def _pick_goal_and_retrieve(
    page, goal_text: str, kitchen: str, robot: str = "", human_steps: str = "auto"
):
    page.click("#tab-tree")
    page.fill("#goal-search", goal_text.split(" [")[0])
    page.click(f"#goal-results li[data-text='{goal_text}']", timeout=60_000)
    page.select_option("#kitchen", kitchen)
    page.select_option("#robot", robot)
    page.fill("#human-steps", human_steps)
    page.click("#retrieve")


@needs_chromium()
def test_page_loads_without_console_errors_and_fetches_nothing_outside(page, server):
    assert page.title() == "foonlogic explore"
    assert "units" in page.inner_text("#kb-info")
    page.wait_for_timeout(300)
    assert page.errors == []
    # the page, its script, its style and its API, all from the server; nothing else
    assert page.requests and all(
        u.startswith(server.url) or u.startswith("data:") for u in page.requests
    ), page.requests
    assert any(u.endswith("/static/vendor/cytoscape.min.js") for u in page.requests)


@needs_chromium()
def test_search_finds_whipped_cream_and_its_neighbourhood(page, foons):
    _search(page, "whipped cream")
    first = page.inner_text("#results li >> nth=0")
    assert first.startswith("whipped cream")
    page.click("#results li[data-text='whipped cream [in [bowl]]']")
    page.wait_for_function("window.explorer.cy && window.explorer.cy.nodes().length > 0")
    node = Node("whipped cream", (State("in", "bowl"),))
    for level in (3, 1):
        made, used, units, count = _expected_neighbourhood(foons, node, level)
        if level != 3:
            page.check(f"input[name=level][value='{level}']")
        # the graph is drawn after the answer arrives: wait for the counts (or time out)
        page.wait_for_function(
            "([n, m]) => window.explorer.cy.nodes().length === n && "
            "window.explorer.cy.nodes('.motion').length === m",
            arg=[count, units],
            timeout=60_000,
        )
        assert page.evaluate("window.explorer.cy.nodes().length") == count
        assert page.evaluate("window.explorer.cy.nodes('.motion').length") == units
        assert f"{count} nodes" in page.inner_text("#graph-info")
    assert page.errors == []


@needs_chromium()
def test_unit_details_show_provenance_links(page):
    _search(page, "whipped cream")
    page.click("#results li[data-text='whipped cream [in [bowl]]']")
    page.wait_for_selector("#unit .unit-box")
    links = page.eval_on_selector_all("#unit a", "as => as.map(a => a.href)")
    assert links and all(h.startswith(("http://", "https://")) for h in links)
    assert "0001-whipped_cream.txt" in page.inner_text("#unit")


@needs_chromium()
def test_tea_tree_shows_8_steps_and_the_cli_probability(page, foons):
    _pick_goal_and_retrieve(page, "tea [sweetened, in [tea cup]]", "tea_kitchen", "nao")
    page.wait_for_selector("#step-count", timeout=60_000)
    cli = _cli_json(
        "retrieve",
        "--foon",
        *foons,
        "--goal",
        str(WEIGHTED / "tea_goal.json"),
        "--kitchen",
        str(WEIGHTED / "tea_kitchen.json"),
        "--robot",
        "nao",
        "--human-steps",
        "auto",
    )
    assert page.inner_text("#step-count") == "8 step(s)"
    assert page.locator("#steps li").count() == 8
    assert page.inner_text("#probability") == f"{100 * cli['success_probability']:.4g}%"
    assert page.evaluate("window.explorer.treeCy.nodes('.motion').length") == 8
    performers = page.evaluate(
        "window.explorer.treeCy.nodes('.motion').map(n => n.hasClass('human') ? 'human' : 'robot')"
    )
    assert performers.count("human") == cli["human_steps"]
    rows = page.locator("#table tbody tr")
    assert rows.count() >= cli["human_steps"] + 1
    assert page.inner_text("#table tr.chosen-row td >> nth=0") == str(cli["human_steps"])
    assert page.errors == []


@needs_chromium()
def test_goal_without_tree_shows_the_missing_items(page, foons):
    _pick_goal_and_retrieve(
        page, "tea [sweetened, in [tea cup]]", "mashed_potato_kitchen", human_steps="0"
    )
    page.wait_for_selector("#missing.shown", timeout=60_000)
    cli = subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "retrieve",
            "--foon",
            *foons,
            "--goal",
            str(WEIGHTED / "tea_goal.json"),
            "--kitchen",
            str(WEIGHTED / "mashed_potato_kitchen.json"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        stdin=subprocess.DEVNULL,
    )
    assert cli.returncode == 2
    because = cli.stdout.split(": ", 1)[1].strip()  # "the robot would need: ..."
    assert page.inner_text("#missing div") == because
    assert page.locator("#missing-items li").count() >= 1
    assert "No task tree" in page.inner_text("#tree-summary")


@needs_chromium()
def test_labels_with_quotes_and_script_are_text(page):
    _search(page, "window.__pwned")
    texts = page.eval_on_selector_all("#results li", "ls => ls.map(l => l.dataset.text)")
    assert any(SCRIPT_LABEL in t for t in texts)
    assert SCRIPT_LABEL in page.inner_text("#results")
    page.click("#results li >> nth=0")
    page.wait_for_selector("#unit .unit-box")
    unit = page.inner_text("#unit")
    assert SCRIPT_LABEL in unit and '"quoted" <img src=x onerror=window.__pwned=2>' in unit
    assert 'spoon "x" </div>' in unit
    assert page.evaluate("window.__pwned") is None
    assert (
        page.locator("script").count() == 2 and page.locator("#results img, #unit img").count() == 0
    )
    hrefs = page.eval_on_selector_all("#unit a", "as => as.map(a => a.getAttribute('href'))")
    assert hrefs == ["https://example.org/video?id=1&t=2"]  # javascript: is no link
    assert "javascript:window.__pwned=3" in unit  # but shown as text
    assert page.errors == []


@needs_chromium()
def test_exports(page, tmp_path):
    _pick_goal_and_retrieve(page, "tea [sweetened, in [tea cup]]", "tea_kitchen", "nao")
    page.wait_for_selector("#step-count", timeout=60_000)
    got = {}
    for button in ("svg", "png", "dot", "json"):
        with page.expect_download(timeout=60_000) as info:
            page.click(f"#tree-{button}")
        path = tmp_path / info.value.suggested_filename
        info.value.save_as(path)
        got[button] = path.read_bytes()
    assert got["svg"].startswith(b"<?xml") and got["svg"].count(b"<rect x=") == 8
    assert b"8. stir (robot 95%)" in got["svg"]
    assert got["png"][:8] == b"\x89PNG\r\n\x1a\n"
    assert got["dot"].decode().count("shape=box") == 8
    tree = json.loads(got["json"])
    assert tree["found"] and len(tree["steps"]) == 8


@needs_chromium()
def test_recordings_tab_shows_steps_and_outcomes(page):
    page.click("#tab-runs")
    page.click("#runs-list li >> nth=0", timeout=60_000)
    page.wait_for_selector("#run table", timeout=120_000)
    assert "status: done" in page.inner_text("#run")
    assert page.locator("#run table tr").count() == 1 + 8
    assert "foonlogic replay" in page.inner_text("#run")


@pytest.mark.parametrize(
    "content, message",
    [
        (None, "no such kitchen file"),
        ('{"label": ', "not valid JSON"),
    ],
)
def test_bad_kitchen_option_fails_before_serving(tmp_path, capsys, content, message):
    from foonlogic.cli import main

    path = tmp_path / "k.json"
    if content is not None:
        path.write_text(content)
    assert main(["explore", "--kitchen", str(path), "--port", "0"]) == 1
    out, err = capsys.readouterr()
    assert message in err and out == ""  # no URL: nothing was served


def test_bad_port_is_a_usage_error(capsys):
    from foonlogic.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["explore", "--port", "70000"])
    assert exc.value.code == 2 and "a port is a number from 0 to 65535" in capsys.readouterr().err
