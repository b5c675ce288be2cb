"""Length-prefixed pickles over file descriptors: how the sandbox's parent and child talk
(standard library only, so the child can import it before anything heavy)."""
from __future__ import annotations

import os
import pickle
import selectors
import struct
import time


def send(fd: int, obj) -> None:
    data = pickle.dumps(obj)
    os.write(fd, struct.pack("!Q", len(data)))
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def read_exact(fd: int, n: int, deadline: float | None) -> bytes | None:
    """n bytes from fd, or None on EOF; raises TimeoutError past `deadline`."""
    buf = bytearray()
    sel = selectors.DefaultSelector()
    sel.register(fd, selectors.EVENT_READ)
    try:
        while len(buf) < n:
            timeout = None if deadline is None else max(deadline - time.monotonic(), 0.0)
            if not sel.select(timeout):
                raise TimeoutError
            chunk = os.read(fd, n - len(buf))
            if not chunk:
                return None
            buf += chunk
    finally:
        sel.close()
    return bytes(buf)


def recv(fd: int, deadline: float | None = None):
    head = read_exact(fd, 8, deadline)
    if head is None:
        return None
    body = read_exact(fd, struct.unpack("!Q", head)[0], deadline)
    return None if body is None else pickle.loads(body)
