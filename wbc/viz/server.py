"""The meshcat server, bound to one address (loopback by default): ``python -m wbc.viz.server``.

meshcat 0.3's server binds its ZMQ socket to 127.0.0.1 but its web server
(tornado) to every interface. This entry point runs the same server with the
web server bound to ``--host`` too, and prints ``zmq_url=...`` and
``web_url=...`` lines as meshcat's does. Its index page is meshcat's with the
script of the IK panel added (:mod:`wbc.viz.ik_panel`); the other files are
meshcat's.
"""

from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path
from typing import Any

import tornado.web
from meshcat.servers.zmqserver import (
    VIEWER_HTML,
    VIEWER_ROOT,
    StaticFileHandlerNoCache,
    WebSocketHandler,
    ZMQWebSocketBridge,
)

from wbc.viz.ik_panel import PAGE_SCRIPT


def index_page() -> str:
    """meshcat's index page with the IK panel's script at the end of its body."""
    page = (Path(VIEWER_ROOT) / VIEWER_HTML).read_text(encoding="utf-8")
    head, sep, tail = page.rpartition("</body>")
    if not sep:  # pragma: no cover - meshcat's page always has a body
        return page + f"<script>{PAGE_SCRIPT}</script>"
    return f"{head}<script>{PAGE_SCRIPT}</script>\n{sep}{tail}"


class IndexHandler(tornado.web.RequestHandler):
    """``/static/`` and ``/static/index.html``: :func:`index_page`, never cached."""

    def initialize(self, page: str) -> None:
        self.page = page

    def get(self, *_: Any) -> None:
        self.set_header("Cache-Control", "no-store, no-cache, must-revalidate, max-age=0")
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write(self.page)


class Bridge(ZMQWebSocketBridge):  # type: ignore[misc]
    """meshcat's ZMQ / websocket bridge, serving :func:`index_page` as its index."""

    def make_app(self) -> tornado.web.Application:
        return tornado.web.Application(
            [
                (r"/static/(index\.html)?", IndexHandler, {"page": index_page()}),
                (r"/static/(.*)", StaticFileHandlerNoCache, {"path": VIEWER_ROOT}),
                (r"/", WebSocketHandler, {"bridge": self}),
            ]
        )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on")
    args = parser.parse_args(argv)
    listen = tornado.web.Application.listen

    @functools.wraps(listen)
    def listen_on_host(self: Any, port: int, address: str = "", **kwargs: Any) -> Any:
        return listen(self, port, address or args.host, **kwargs)

    tornado.web.Application.listen = listen_on_host  # type: ignore[method-assign,assignment]
    bridge = Bridge(host=args.host)
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}")
    sys.stdout.flush()
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
