"""Bring your own plant, take the controller into your loop.

- :mod:`.gym`: adaptfuzz controllers as Gymnasium policies, adaptfuzz's plants as Gymnasium
  environments (extra ``adaptfuzz[gym]``; the module is :mod:`adaptfuzz.interop.gym`);
- :mod:`.control`: python-control systems from adaptfuzz's plants and controllers, and
  python-control systems as adaptfuzz plants (extra ``adaptfuzz[control]``).

The third-party packages are imported only when used; a missing one raises ImportError naming
the extra that brings it (:func:`adaptfuzz.extras.require`, re-exported here).
"""

from __future__ import annotations

from ..extras import require

__all__ = ["require"]
