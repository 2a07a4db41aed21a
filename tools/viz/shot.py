"""Screenshots of scene.html in Debian's headless Chromium (/usr/bin/chromium, driven by
Playwright's Python package; Playwright downloads no browser here), served from a loopback HTTP
server. The browser is kept off the network: the flags below, a fresh user-data-dir, and a page
that needs nothing but its own file (every other request is aborted and reported).
"""

import contextlib
import functools
import http.server
import os
import tempfile
import threading

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
OFFLINE_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
# WebGL without a GPU: ANGLE's software renderer (SwiftShader), which Chromium only enables
# for WebGL when asked.
WEBGL_FLAGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
VIEWPORT = {"width": 1100, "height": 700}


class _Quiet(http.server.SimpleHTTPRequestHandler):
    """Static files, no request log; /favicon.ico is 204 No Content (the browser asks for it on
    its own, and a 404 would be a console error)."""

    def log_message(self, *a):
        pass

    def do_GET(self):
        if self.path.split("?")[0] == "/favicon.ico":
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()


@contextlib.contextmanager
def serve(directory):
    """A loopback HTTP server for `directory` on a free port; yields its base URL."""
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=directory))
    th = threading.Thread(target=srv.serve_forever, daemon=True)
    th.start()
    try:
        yield f"http://127.0.0.1:{srv.server_address[1]}/"
    finally:
        srv.shutdown()
        srv.server_close()
        th.join(timeout=5)


def available():
    """None if a screenshot can be taken here, else why not."""
    if not os.access(CHROMIUM, os.X_OK):
        return f"no browser at {CHROMIUM} (Debian package chromium, scripts/deps.sh)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Python package playwright missing (tools/requirements.txt)"
    return None


def render(html_path, times, timeout_s=60.0):
    """Load html_path from a loopback server, wait for the Meshcat animation, pause it and take one
    PNG per animation time in `times` [s]. Returns {"png": [bytes], "console": [(type, text)],
    "page_errors": [text], "blocked": [url], "info": {...}} (info: WebGL renderer, animation
    duration)."""
    from playwright.sync_api import sync_playwright
    console, page_errors, blocked, pngs = [], [], [], []
    directory, name = os.path.split(os.path.abspath(html_path))
    with serve(directory) as base, tempfile.TemporaryDirectory(prefix="viz-chromium-") as profile, \
            sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, headless=True, args=OFFLINE_FLAGS + WEBGL_FLAGS,
            viewport=VIEWPORT, device_scale_factor=1, timeout=timeout_s * 1000)
        try:
            def route(r):
                if r.request.url.startswith(base) or r.request.url.startswith("data:"):
                    r.continue_()
                else:
                    blocked.append(r.request.url)
                    r.abort()
            ctx.route("**/*", route)
            page = ctx.pages[0] if ctx.pages else ctx.new_page()
            page.on("console", lambda m: console.append((m.type, m.text)))
            page.on("pageerror", lambda e: page_errors.append(str(e)))
            page.goto(base + name, wait_until="load", timeout=timeout_s * 1000)
            page.wait_for_function("() => window.viewer && viewer.animator && viewer.animator.actions.length > 0"
                                   " && viewer.animator.duration > 0", timeout=timeout_s * 1000)
            info = page.evaluate("""() => {
                const gl = viewer.renderer.getContext();
                const ext = gl.getExtension('WEBGL_debug_renderer_info');
                return {renderer: ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
                        duration: viewer.animator.duration, actions: viewer.animator.actions.length};
            }""")
            for t in times:
                page.evaluate("""(t) => new Promise(done => {
                    viewer.animator.pause(); viewer.animator.seek(t); viewer.set_dirty();
                    requestAnimationFrame(() => requestAnimationFrame(() => done()));
                })""", float(t))
                pngs.append(page.screenshot(type="png"))
        finally:
            ctx.close()
    return {"png": pngs, "console": console, "page_errors": page_errors, "blocked": blocked, "info": info}
