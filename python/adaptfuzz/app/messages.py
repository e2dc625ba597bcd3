"""The app's redraws reach the page as one message each (see `one_message`)."""

from __future__ import annotations

from contextlib import contextmanager

__all__ = ["one_message", "send_together"]


@contextmanager
def one_message(doc):
    """Send the changes made inside to the page as one message.

    Bokeh's server sends a message per changed property, even under ``doc.hold``, and the page
    applies each in its own task and may paint its plots between two of them: a redraw painted
    some plots two or three times. A PATCH-DOC message of Bokeh's protocol holds a list of
    changes; here the session's handler of document changes collects them while they are made
    (held, so that Bokeh combines repeated changes of a property), and they go to each
    connection of the session as one message. Outside a server session (a bare document, as in
    the tests), or with a Bokeh server whose session has none of these parts, the changes go
    as Bokeh sends them.

    Parameters
    ----------
    doc : bokeh.document.Document
        The document, changed inside the block (by a callback that holds its lock, as a
        next-tick callback does).
    """
    session = getattr(getattr(doc, "session_context", None), "_session", None)
    conns = getattr(session, "_subscribed_connections", None)
    if session is None or conns is None or not hasattr(session, "_pending_writes"):
        doc.hold("combine")
        try:
            yield
        finally:
            doc.unhold()
        return
    events = []
    session._document_patched = events.append  # shadows the method that sends one message per change
    doc.hold("combine")
    try:
        yield
    finally:
        try:
            doc.unhold()  # hands the held changes to the handler above
        finally:
            del session._document_patched
        send_together(session, conns, events)


def send_together(session, conns, events) -> None:
    """Send a session's document changes to each of its connections as one PATCH-DOC message.

    Through Bokeh's own handler, a message per change, when the session is not under the
    document's lock or its connections lack the parts used here.

    Parameters
    ----------
    session : bokeh.server.session.ServerSession
        The session.
    conns : iterable
        Its connections.
    events : list
        The document's changes, in order.
    """
    writes = session._pending_writes
    messages = []
    if writes is not None:
        try:
            for conn in list(conns):
                # a change the page itself made is not echoed to it (as Bokeh does)
                mine = [e for e in events if not (e.setter is session and conn is session._current_patch_connection)]
                if mine:
                    messages.append((conn._socket.send_message, conn.protocol.create("PATCH-DOC", mine)))
        except AttributeError:
            writes = None
    if writes is None:
        for e in events:
            session._document_patched(e)
        return
    for send, message in messages:
        writes.append(send(message))
