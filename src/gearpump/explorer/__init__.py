"""The design explorer (``gearpump serve``): a web page over the package's analyses.

:func:`serve` starts the server on a design read from a pump file; :mod:`.app` is the Tornado
application and its JSON API, :mod:`.designs` the edited designs, :mod:`.compute` what is
computed for them and :mod:`.jobs` the background jobs.
"""

from __future__ import annotations

__all__ = ["serve"]


def serve(pump_path, host: str = "127.0.0.1", port: int = 8765, ready=None) -> None:
    """Serve the explorer on ``host:port`` until interrupted.

    Parameters
    ----------
    pump_path : str or Path
        The pump file of design A.
    host : str
        The address to bind (the loopback address unless told otherwise).
    port : int
        The TCP port (0: any free port).
    ready : callable, optional
        Called with the URL once the server listens.
    """
    import asyncio

    from gearpump.explorer.app import make_app
    from gearpump.explorer.designs import Design

    design = Design.from_file(pump_path)
    app = make_app(design)
    sock = _bound_socket(host, port)           # a port in use is refused before any loop runs

    async def main():
        from tornado.httpserver import HTTPServer

        server = HTTPServer(app)
        server.add_sockets([sock])
        bound = sock.getsockname()[1]
        shown = f"[{host}]" if ":" in host else host
        url = f"http://{shown}:{bound}/"
        app.settings["explorer"].preview("A")       # computed while the browser connects
        if ready is not None:
            ready(url)
        try:
            await asyncio.Event().wait()
        finally:
            server.stop()
            app.settings["explorer"].jobs.shutdown()

    try:
        asyncio.get_running_loop()
    except RuntimeError:                       # the usual case: no loop in this thread
        asyncio.run(main())
        return
    import threading  # called from a running loop (a notebook)

    failure = []

    def run_elsewhere():
        try:
            asyncio.run(main())
        except BaseException as exc:  # shown in the caller's thread
            failure.append(exc)

    thread = threading.Thread(target=run_elsewhere, name="gearpump-explorer", daemon=True)
    thread.start()
    thread.join()
    if failure:
        raise failure[0]


def _bound_socket(host: str, port: int):
    """A listening, non-blocking socket on ``host:port``, closed again when binding fails."""
    import socket

    family, kind, proto, _, address = socket.getaddrinfo(
        host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)[0]
    sock = socket.socket(family, kind, proto)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen(128)
        sock.setblocking(False)
    except OSError:
        sock.close()
        raise
    return sock
