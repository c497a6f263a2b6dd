"""The live explorers' canvas: an ipympl widget that blits slider steps and sends fast PNGs.

In a live kernel an explorer's figure sits on a :class:`LiveCanvas`. It makes its pictures as
:class:`motionlib.viz._blit.Blitting` does (a blit when that gives the full draw's picture, else
a full draw; the module notes there say when) and sends each to the browser at once:

- **Fast PNG.** Pictures (full or, as ipympl does, the difference to the last one) are encoded
  with zlib level 1 (PIL ``compress_level=1``): several times faster than the default level for
  a somewhat larger image, which a local browser receives at once.

References: matplotlib's WebAgg protocol (a ``full`` or ``diff`` image mode followed by a PNG).
"""

from __future__ import annotations

from io import BytesIO

import numpy as np
from ipympl.backend_nbagg import Canvas
from PIL import Image

from ._blit import Blitting

#: zlib level of the PNG pictures sent to the browser (1: fastest).
PNG_LEVEL = 1


class LiveCanvas(Blitting, Canvas):
    """An ipympl canvas that blits slider steps (2-D, and 3-D with a fixed view) and sends
    fast-compressed PNGs.

    ``draw()`` is a full draw that also keeps the background; ``draw_changed()`` is what a live
    explorer calls after ``update``: a blit when it gives the full draw's picture, else a full
    draw. Both send the picture to the browser at once. A ``draw`` request from the browser
    (after ``draw_idle``, e.g. while a point is dragged or a 3-D view turned) is answered by
    ``draw_changed`` too.
    """

    def _picture_ready(self) -> None:
        """Send the new picture to the browser now (ipympl's ``refresh_all`` asks
        :meth:`get_diff_image` for it)."""
        self._png_is_old = True
        self.manager.refresh_all()

    def handle_draw(self, event: dict) -> None:
        """The browser asks for a picture (after ``draw_idle``): send only what changed."""
        self.draw_changed()

    # ----------------------------------------------------------------------------------------
    # the picture sent to the browser
    # ----------------------------------------------------------------------------------------

    def get_diff_image(self) -> bytes | None:
        """The next picture as a PNG at zlib level :data:`PNG_LEVEL`: the whole picture, or
        (ipympl's ``diff`` mode) only the pixels changed since the last one, the rest left
        transparent; None when nothing new was drawn."""
        if not self._png_is_old:
            return None
        rgba = np.asarray(self.get_renderer().buffer_rgba())
        words = rgba.view(np.uint32)[..., 0]
        whole = (
            self._force_full
            or words.shape != self._last_buff.shape
            or bool(np.any(rgba[..., 3] != 255))
        )
        if whole:
            self.set_image_mode("full")
            picture = words
        else:
            self.set_image_mode("diff")
            picture = np.where(words != self._last_buff, words, np.uint32(0))
        self._last_buff = words.copy()
        self._force_full = False
        self._png_is_old = False
        image = Image.fromarray(
            np.ascontiguousarray(picture).view(np.uint8).reshape(*picture.shape, 4)
        )
        with BytesIO() as out:
            image.save(out, format="png", compress_level=PNG_LEVEL)
            return out.getvalue()
