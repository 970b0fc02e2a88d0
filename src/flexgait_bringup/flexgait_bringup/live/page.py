"""The gait picker page over HTTP: a small server thread that answers three GET paths only.

    /             picker.html (a plain page with a small script: no build step)
    /config.json  the WebSocket port, the human region, the library's basis points and hull
    /layout.json  the Foxglove layout (flexgait.layout.json)

Anything else is 404 (no directory listing, no file outside these three), other methods 405.
"""
from __future__ import annotations

import json
import pathlib
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

HERE = pathlib.Path(__file__).resolve().parent
PAGE = HERE / "picker.html"
LAYOUT = HERE / "flexgait.layout.json"


def page_config(library_path: str | None, ws_port: int) -> dict:
    """What the page needs besides live data: the plane's fixed content."""
    from flexgait_supraspinal.gait_region import HUMAN_REGION_POLYGON
    from flexgait_supraspinal.library import GaitLibrary

    lib = GaitLibrary.load(library_path)
    return {"ws_port": int(ws_port), "library": pathlib.Path(lib.name).name,
            "basis": [[p.cadence_steps_per_min, p.step_length_m] for p in lib.points],
            "covered": [[float(c), float(s)] for c, s in lib.covered_region()],
            "human_region": [list(v) for v in HUMAN_REGION_POLYGON]}


class PageServer:
    def __init__(self, host: str, port: int, config: dict):
        files = {"/": (PAGE.read_bytes(), "text/html; charset=utf-8"),
                 "/config.json": (json.dumps(config).encode(), "application/json"),
                 "/layout.json": (LAYOUT.read_bytes(), "application/json")}

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self):  # noqa: N802 (http.server's name)
                body, ctype = files.get(self.path.split("?", 1)[0], (None, None))
                if body is None:
                    self.send_error(404, "only /, /config.json and /layout.json are served")
                    return
                self.send_response(200)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

            def do_POST(self):  # noqa: N802
                self.send_error(405, "read-only: GET only")

            do_PUT = do_DELETE = do_PATCH = do_POST  # noqa: N815

            def log_message(self, *args):
                pass

        self.httpd = ThreadingHTTPServer((host, port), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self.url = f"http://{host}:{self.port}/"
        self.thread = threading.Thread(target=self.httpd.serve_forever, name="live-page", daemon=True)
        self.thread.start()

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
