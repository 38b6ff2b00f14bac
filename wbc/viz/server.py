"""The meshcat server, bound to one address (loopback by default): ``python -m wbc.viz.server``.

meshcat 0.3's server binds its ZMQ socket to 127.0.0.1 but its web server
(tornado) to every interface. This entry point runs the same server with the
web server bound to ``--host`` too, and prints ``zmq_url=...`` and
``web_url=...`` lines as meshcat's does.
"""

from __future__ import annotations

import argparse
import functools
import sys
from typing import Any

import tornado.web
from meshcat.servers.zmqserver import ZMQWebSocketBridge


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on")
    args = parser.parse_args(argv)
    listen = tornado.web.Application.listen

    @functools.wraps(listen)
    def listen_on_host(self: Any, port: int, address: str = "", **kwargs: Any) -> Any:
        return listen(self, port, address or args.host, **kwargs)

    tornado.web.Application.listen = listen_on_host  # type: ignore[method-assign,assignment]
    bridge = ZMQWebSocketBridge(host=args.host)
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}")
    sys.stdout.flush()
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
