"""The local web app: tune an experiment live in the browser (``adaptfuzz app``, docs/app.md).

It needs the ``app`` extra (``pip install adaptfuzz[app]``: Bokeh and tomli-w); importing this
package without them raises an `ImportError` that says so.

From Python, as the command does (it blocks until Ctrl-C or SIGTERM, then returns 0):

```python
from adaptfuzz.app import serve
serve("paper", port=5006, open_browser=False)
```
"""

from __future__ import annotations

try:
    import bokeh  # noqa: F401
    import tomli_w  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the environment
    raise ImportError(f"the app needs the 'app' extra: pip install 'adaptfuzz[app]' ({exc.name} is missing)") from exc

from .server import make_server, serve

__all__ = ["serve", "make_server"]
