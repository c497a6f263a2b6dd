"""Blitting: a slider step drawn by repainting only what changed, with a full draw's picture.

A slider step of an explorer changes the data of a few artists. Drawing the whole figure again
re-renders everything else too (tick labels, legends, titles: most of the cost). The
:class:`Blitting` mixin gives a matplotlib Agg canvas (one with ``get_renderer``,
``copy_from_bbox`` and ``restore_region``) a ``draw_changed()`` that does less, with the same
picture as a result. Two canvases use it: ``LiveCanvas`` (:mod:`motionlib.viz._live_canvas`,
an ipympl widget in a live kernel, which also sends fast-compressed PNGs) and
:class:`BlittingCanvas` (a plain Agg canvas: the static site's precomputed pictures, no ipympl
needed). How they work:

- **Front and background.** Artists an update changed (found by their ``stale`` flag, or a
  part's: a legend's text) form the *front*; so does every artist painted after (above) a front
  artist of its axes, in ``Axes.draw``'s order (stable sort by ``zorder``), wherever the two may
  share pixels (padded extents overlap; a plain line is tested along its path, a line of
  markers alone marker by marker), and a legend at
  ``loc="best"`` (it moves with the data). Everything else is the *background*. A full draw
  paints the background with the front left out (``set_animated``), keeps a copy of it
  (``copy_from_bbox``), then paints the front in paint order: the full draw's picture, since no
  background artist above a front one touches it.
- **Blit.** :meth:`Blitting.draw_changed` restores the kept background and paints only the
  front, when that gives the full draw's picture: no limits, size, resolution, axes position,
  set of artists or order of the background's artists changed, no images or layout engine, no
  overlapping axes, figure texts clear of the axes. An artist new to the front widens it (one
  full draw). A full draw also widens the front to every artist painted after a front one that
  may touch it (a turned view or a new size moves every artist), so its picture is the plain
  full draw's.
- **3-D axes** (``Axes3D``) are blitted too while their view stays: elevation, azimuth, roll,
  vertical axis, limits, box aspect, projection (focal length, infinite for orthographic, and
  distance) and the projection matrix they give, axis and grid switches (a drag that turns the view, a zoom:
  a full draw, whose background the next steps use). ``Axes3D.draw`` paints the axes' panes,
  grid lines and axes (ticks, labels) before its other artists: background, while the view
  stays (a change to one of its axes, or to the axes' patch: a full draw). Before each step's
  decision the 3-D axes are projected as ``Axes3D.draw`` does (its projection matrix, each
  collection's and patch's ``do_3d_projection``, and with ``computed_zorder`` their zorders
  from the depth order, the nearest painted last), after the changed artists were found (a
  projection marks an artist changed), so that the front is painted in the order the full
  draw would use after the change, and a 3-D line's or collection's painted extent is that of
  its new projection; a background whose own order changed (a background collection moved in
  depth past another background artist) makes a full draw. A changed title of a 3-D axes whose
  place matplotlib computes (``set_title`` without ``y``) is placed as ``Axes.draw`` would
  before it is painted: at the top of the axes when nothing reaches above it (checked without
  measuring the axes: :func:`_titles_at_top`), else by ``_update_title_position`` itself.
- **Axes whose limits changed.** When only some axes' view limits changed (an acceleration
  panel whose limits follow its values), those axes are drawn anew, whole (background, ticks,
  labels), and the rest is blitted: in each such axes' region (where it paints, before and
  after the change: its box grown by its ticks, its tick and axis labels, titles and every
  artist not clipped to it, padded; see ``_region``) the kept picture of the bare
  figure (its patch alone) is put back, the axes is drawn there with its front left out, the
  background is kept again, and the front is painted as in a blit. This gives the full draw's
  picture when no other axes and no figure text paint in that region: the regions are checked
  against every other axes' tight bounding box and every figure text (else a full draw). The
  axis of such an axes, which changed with its limits alone, does not join the front.
  Only 2-D axes are drawn anew so; otherwise (size, layout, a 3-D view) the figure is drawn
  in full.

References: matplotlib's "Faster rendering by using blitting" (``copy_from_bbox``,
``restore_region``, ``draw_artist``).
"""

from __future__ import annotations

from operator import attrgetter
from typing import Any

import numpy as np
from matplotlib.axis import Axis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import Collection
from matplotlib.image import AxesImage
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.spines import Spine
from matplotlib.text import Annotation, Text
from matplotlib.transforms import Bbox
from mpl_toolkits.mplot3d import art3d, proj3d


def paint_order(ax) -> list[Any]:
    """The artists of an axes in the order ``Axes.draw`` paints them (after its patch; a 3-D
    axes paints its panes, grid lines and axes before them, and orders its collections and
    patches by the zorders its last projection gave them: see :func:`project_3d`)."""
    artists = ax.get_children()
    artists.remove(ax.patch)
    if not (ax.axison and ax.get_frame_on()):
        artists = [a for a in artists if a not in ax.spines.values()]
    if not ax.axison:
        artists = [a for a in artists if a not in ax._axis_map.values()]
    return sorted((a for a in artists if not a.get_animated()), key=attrgetter("zorder"))


def _layout_on_draw(fig) -> bool:
    """Whether a layout engine places the axes anew at each draw (``tight_layout()`` once
    leaves a placeholder engine, which does nothing)."""
    engine = fig.get_layout_engine()
    return engine is not None and not isinstance(engine, PlaceHolderLayoutEngine)


#: Extra pixels around an artist's extent when deciding whether two artists may touch
#: (antialiasing, line caps and joins).
PAD = 3.0

_EXTENTS = (Line2D, Text, Legend, Patch)


def _collection_extent(artist) -> Bbox | None:
    """A 3-D line or polygon collection's painted extent in pixels, padded: the box of its
    projected paths' vertices (:func:`project_3d`) grown by its widest line; None when that
    may not hold it (offsets, hatches, path effects, mitred joins, nothing to measure)."""
    if artist.get_path_effects() or artist.get_hatch() is not None:
        return None
    if artist.get_joinstyle() not in (None, "round", "bevel"):
        return None  # a mitre can reach far beyond the vertices
    if np.any(artist.get_offsets() != 0) or not artist.get_transform().is_affine:
        return None
    paths = artist.get_paths()
    if not paths:
        return None
    vertices = np.concatenate(
        [np.ma.getdata(path.vertices).reshape(-1, 2) for path in paths]
    )  # a masked vertex is not drawn: counting it too keeps the box a superset
    vertices = artist.get_transform().transform(vertices)
    vertices = vertices[np.all(np.isfinite(vertices), axis=1)]
    if not len(vertices):
        return None
    widths = np.asarray(artist.get_linewidths(), dtype=float)
    pad = PAD + (float(widths.max()) if widths.size else 0.0) * artist.figure.dpi / 72.0
    return Bbox([vertices.min(axis=0), vertices.max(axis=0)]).padded(pad)


def _extent(artist, renderer):
    """The artist's painted extent in pixels, padded; None when it cannot be trusted.

    A 3-D line's or line or polygon collection's extent is that of its last projection
    (:func:`project_3d` projects it); a 3-D text or patch places itself at its own draw: no
    extent.
    """
    if isinstance(artist, (art3d.Line3DCollection, art3d.Poly3DCollection)):
        return _collection_extent(artist)
    if not isinstance(artist, _EXTENTS) or isinstance(artist, (art3d.Text3D, art3d.Patch3D)):
        return None
    if isinstance(artist, Text) and artist.get_bbox_patch() is not None:
        return None  # its box is painted beyond the text's extent
    if isinstance(artist, Patch):
        if isinstance(artist, Spine):
            # A spine's outline follows its axes' limits only when it is drawn; placed now as
            # its draw would (else it is where the old limits put it, far too long or short).
            artist._adjust_location()
        # the outline itself (a spine's own extent would take in its axis's ticks, slowly)
        box = artist.get_path().get_extents(artist.get_transform())
    else:
        box = artist.get_window_extent(renderer)
    pad = PAD
    if isinstance(artist, (Line2D, Patch)):
        pad += (artist.get_linewidth() or 0.0) * artist.figure.dpi / 72.0
    if isinstance(artist, Legend):
        overhang = _legend_overhang(artist)
        if overhang is None:
            return None
        pad += overhang
    box = box.padded(pad)
    return box if np.all(np.isfinite(box.extents)) else None


def _placed_by_data(artist) -> bool:
    """A legend at ``loc="best"`` moves away from the data at each draw."""
    return isinstance(artist, Legend) and getattr(artist, "_loc", 0) == 0


def _may_touch(low, low_box, high, high_box) -> bool:
    """Whether ``low`` (painted first) may share pixels with ``high``: their padded extents
    overlap (anything whose extent matplotlib does not give reliably counts as touching); a
    plain line is tested along its path, and a line of markers alone marker by marker, not
    only by their bounding box."""
    if low_box is None or high_box is None:
        return True
    if not low_box.overlaps(high_box):
        return False
    if _markers_only(low):
        return _markers_touch(low, high_box)
    plain_line = (
        isinstance(low, Line2D)
        and low.get_marker() in ("None", None, "", " ")
        and low.get_drawstyle() == "default"
    )
    if plain_line:
        path = low.get_transform().transform_path(low.get_path())
        if not np.all(np.isfinite(path.vertices)):
            return True  # gaps (NaN): the bounding boxes overlap, which is enough
        grown = high_box.padded(PAD + low.get_linewidth() * low.figure.dpi / 72.0)
        return bool(path.intersects_bbox(grown, filled=False))
    return True


#: What a line's marker or line style is when it draws none.
_NO_MARKER = ("None", "none", None, "", " ")
_NO_LINE = ("None", "none", "", " ")


def _pixels_of(box, shape) -> tuple[slice, slice]:
    """The rows and columns of a buffer of ``shape`` (rows from the top) that a display box
    (pixels, y upwards) covers, whole pixels, clipped to the buffer."""
    height, width = shape[:2]
    left, right = max(0, int(np.floor(box.x0))), min(width, int(np.ceil(box.x1)))
    top, bottom = max(0, int(np.floor(height - box.y1))), min(height, int(np.ceil(height - box.y0)))
    return slice(top, bottom), slice(left, right)


def _markers_only(line) -> bool:
    """A line drawn as its markers alone, one at every point (control points, keys)."""
    return (
        isinstance(line, Line2D)
        and line.get_linestyle() in _NO_LINE
        and line.get_marker() not in _NO_MARKER
        and line.get_markevery() is None
    )


def _marker_reach(line) -> float:
    """How far (points) a line's marker paints from its point: its own path at the marker
    size, and half its edge."""
    marker = line._marker  # the MarkerStyle the line paints (its path, in marker sizes)
    shape = marker.get_path().get_extents(marker.get_transform())
    furthest = max(abs(shape.x0), abs(shape.x1), abs(shape.y0), abs(shape.y1))
    return furthest * line.get_markersize() + 0.5 * line.get_markeredgewidth()


def _markers_touch(line, box) -> bool:
    """Whether a marker of ``line`` (each painted around its point: the marker's own path at
    the marker size, its edge, the pad) reaches into ``box``."""
    points = line.get_transform().transform(line.get_xydata())
    if not np.all(np.isfinite(points)):
        return True
    grown = box.padded(_marker_reach(line) * line.figure.dpi / 72.0 + PAD)
    inside = (
        (points[:, 0] >= grown.x0)
        & (points[:, 0] <= grown.x1)
        & (points[:, 1] >= grown.y0)
        & (points[:, 1] <= grown.y1)
    )
    return bool(inside.any())


def _legend_overhang(legend) -> float | None:
    """How far (pixels) a legend may paint beyond its frame: half its frame's line, or a
    handle's marker (:func:`_marker_reach`) or half its line, drawn at its own size from the
    middle of the handle's box however small that box is; None for a handle of another
    kind."""
    reach = 0.5 * legend.legendPatch.get_linewidth()
    for handle in legend.legend_handles:
        if handle is None:
            continue
        if isinstance(handle, Line2D):
            if handle.get_marker() not in _NO_MARKER:
                reach = max(reach, _marker_reach(handle))
            if handle.get_linestyle() not in _NO_LINE:
                reach = max(reach, 0.5 * handle.get_linewidth())
        elif isinstance(handle, Patch):
            reach = max(reach, 0.5 * handle.get_linewidth())
        else:
            return None
    return reach * legend.figure.dpi / 72.0


def _parts(artist) -> list[Any]:
    """An artist and the artists it is made of (a legend's texts and handles, ...); an axis is
    taken as one (its own methods mark it changed)."""
    if isinstance(artist, Axis):
        return [artist]
    found = [artist]
    for child in artist.get_children():
        found.extend(_parts(child))
    return found


def _changed(artist) -> bool:
    """Whether the artist or one of its parts changed since it was drawn (its ``stale`` flag:
    a part's change, e.g. a legend text's ``set_text``, does not always reach its owner)."""
    return any(part.stale for part in _parts(artist))


def _is_3d(ax) -> bool:
    return getattr(ax, "name", "") == "3d"


def view_3d(ax) -> tuple:
    """What the projection of a 3-D axes depends on: elevation, azimuth, roll, vertical axis,
    limits, box aspect, focal length (infinite: orthographic) and distance, the switches of its
    axes and grid and of the depth order, and the projection matrix these give (``get_proj``)."""
    return (
        ax.elev,
        ax.azim,
        ax.roll,
        ax._vertical_axis,
        tuple(ax.get_w_lims()),
        tuple(np.asarray(ax._box_aspect, dtype=float)),
        ax._focal_length,
        ax._dist,
        ax._axis3don,
        ax._draw_grid,
        ax.computed_zorder,
        ax.get_proj().tobytes(),
    )


def project_3d(ax) -> None:
    """Project a 3-D axes as ``Axes3D.draw`` does before it paints: its projection matrix, then
    each visible collection's and patch's ``do_3d_projection`` (with ``computed_zorder``, their
    zorders in depth order: the farthest first, above the axes' grid), and each 3-D line's
    2-D data (which ``Line3D.draw`` sets). The same state the full draw paints from, so that a
    blit paints the front in the full draw's order and measures its new extents."""
    ax.M = ax.get_proj()
    ax.invM = np.linalg.inv(ax.M)
    projected = [a for a in ax._children if isinstance(a, (Collection, Patch)) and a.get_visible()]
    if ax.computed_zorder:
        offset = max(axis.get_zorder() for axis in ax._axis_map.values()) + 1
        collection_zorder = patch_zorder = offset
        for artist in sorted(projected, key=lambda a: a.do_3d_projection(), reverse=True):
            if isinstance(artist, Collection):
                artist.zorder = collection_zorder
                collection_zorder += 1
            else:
                artist.zorder = patch_zorder
                patch_zorder += 1
    else:
        for artist in projected:
            artist.do_3d_projection()
    for line in ax.lines:
        if isinstance(line, art3d.Line3D):
            xs, ys, zs = line.get_data_3d()
            if line._axlim_clip or np.any(art3d._scale_invalid_mask(xs, ys, zs, ax)):
                line.set_data([np.nan], [np.nan])  # no extent: whatever it paints touches
            else:
                x2, y2, _, _ = proj3d._scale_proj_transform_clip(xs, ys, zs, ax)
                line.set_data(x2, y2)


def _region(ax, renderer, axis_box: Any = None):
    """Where a 2-D axes paints, in pixels, padded by :data:`PAD` for antialiasing: its box
    grown by the longest tick mark and the widest spine, its axes' tick labels, axis labels
    and offset texts, its titles, and every visible artist not clipped to it (a legend, a
    text); an artist clipped to the axes paints within its box.

    (Cheaper than ``Axes.get_tightbbox``, which lays out the title again and takes in each
    spine's ticks.) ``axis_box(axis)`` gives an axis' tight box (default: measured anew).
    """
    if axis_box is None:
        axis_box = lambda axis: axis.get_tightbbox(renderer)  # noqa: E731
    scale = ax.figure.dpi / 72.0
    ticks = [
        line.get_markersize() + line.get_markeredgewidth()
        for axis in ax._axis_map.values()
        for tick in axis.majorTicks[:1] + axis.minorTicks[:1]
        for line in (tick.tick1line, tick.tick2line)
    ]
    spines = [spine.get_linewidth() for spine in ax.spines.values() if spine.get_visible()]
    reach = (max(ticks, default=0.0) + max(spines, default=0.0)) * scale
    boxes = [ax.bbox.padded(reach)]
    skip = {id(ax.patch), *map(id, ax.spines.values())}
    for axis in ax._axis_map.values():
        skip.add(id(axis))
        if axis.get_visible():
            boxes.append(axis_box(axis))
    for title in (ax.title, ax._left_title, ax._right_title):
        skip.add(id(title))
        if title.get_visible() and title.get_text():
            boxes.append(title.get_window_extent(renderer))
    for artist in ax.get_children():
        if id(artist) in skip or not artist.get_visible() or artist._fully_clipped_to_axes():
            continue
        boxes.append(artist.get_tightbbox(renderer))
    found = [b for b in boxes if b is not None and np.all(np.isfinite(b.extents))]
    return Bbox.union(found).padded(PAD)


def _titles_at_top(ax, renderer) -> bool:
    """Put an axes' titles where ``Axes._update_title_position`` (matplotlib 3.11) puts them
    when nothing reaches above the axes, at ``y = 1`` of the axes, and say whether that is
    where it puts them: no title text (it leaves them), or no top ticks or label, no twin,
    child or aligned axes, no y offset text (what the axes' last draw left), the axes' top on
    the figure, and no titled title starting below it. False: call it (it measures the axes'
    axes anew, about 5 ms for a 3-D one)."""
    titles = (ax.title, ax._left_title, ax._right_title)
    if not any(t.get_text() for t in titles):
        return True
    fig = ax.get_figure(root=False)
    if (
        ax.child_axes
        or len(ax._twinned_axes.get_siblings(ax)) > 1
        or len(fig._align_label_groups["title"].get_siblings(ax)) > 1
        or ax.xaxis.get_ticks_position() in ("top", "unknown")
        or ax.xaxis.get_label_position() == "top"
    ):
        return False
    offset = ax.yaxis.offsetText
    if offset.get_visible() and offset.get_text():
        return False
    top = ax.spines.get("outline", ax).get_window_extent().ymax
    if top < 0:
        return False
    for title in titles:
        title.set_position((title.get_position()[0], 1.0))
    return all(t.get_window_extent(renderer).ymin >= top for t in titles if t.get_text())


def _title_places(ax) -> list[tuple[float, float]]:
    """Where an axes' titles are (``Axes.draw`` places them anew, above top ticks)."""
    return [tuple(t.get_position()) for t in (ax.title, ax._left_title, ax._right_title)]


class Blitting:
    """Blitting of slider steps (2-D axes, and 3-D with a fixed view) for an Agg canvas.

    Put before the canvas class in the bases (``class C(Blitting, FigureCanvasAgg)``): it uses
    only what ``FigureCanvasAgg`` has (``figure``, ``get_renderer``, ``copy_from_bbox``,
    ``restore_region``, its ``draw`` for a figure a blit cannot make). ``draw()`` is a full
    draw that also keeps the background; ``draw_changed()`` is what an explorer calls after
    ``update``: a blit when it gives the full draw's picture, else a full draw. Either way the
    picture ends in the canvas' buffer (``buffer_rgba``), and :meth:`_picture_ready` is told
    (a live canvas sends it to the browser then).
    """

    def __init__(self, figure, *args: Any, **kwargs: Any) -> None:
        super().__init__(figure, *args, **kwargs)
        self._background = None
        #: The artists (by id) painted over the kept background at each step.
        self._front: set[int] = set()
        #: Painted extents of the artists (by id) since the last full draw.
        self._extents: dict[int, Any] = {}
        #: For a legend or text (by id): the region it last painted, the pixels there before
        #: and after (:meth:`_paint`).
        self._painted: dict[int, tuple] = {}
        self._key: tuple | None = None
        #: The bare figure (its patch alone) as RGBA pixels, kept at each full draw.
        self._bare: np.ndarray | None = None
        #: Each axes' painted region (by id) when it was last drawn: its padded tight box.
        self._regions: dict[int, Any] = {}
        #: The same, computed for the picture being made.
        self._now: dict[int, Any] = {}
        #: Each axis' tight box (by id) and what it depends on, from its last measurement.
        self._axis_boxes: dict[int, tuple] = {}
        #: How the last picture was made: "full", "blit" or "axes" (some axes drawn anew, the
        #: rest blitted; the tests read it).
        self.last_draw = ""

    # ----------------------------------------------------------------------------------------
    # drawing
    # ----------------------------------------------------------------------------------------

    def _state(self) -> tuple:
        """What a blit needs unchanged since the background was kept: per axes (by position)
        its id, view limits, box, set of artists, the order of its background's artists and
        (3-D) its view (:func:`view_3d`)."""
        fig = self.figure
        return (
            tuple(fig.bbox.bounds),
            fig.dpi,
            tuple(map(id, fig.get_children())),
            tuple(
                (
                    id(ax),
                    tuple(ax.viewLim.bounds),
                    tuple(ax.bbox.bounds),
                    frozenset(map(id, order)),
                    tuple(id(a) for a in order if id(a) not in self._front),
                    view_3d(ax) if _is_3d(ax) else None,
                )
                for ax in fig.axes
                for order in [paint_order(ax)]
            ),
        )

    def _blit_possible(self) -> bool:
        fig = self.figure
        if _layout_on_draw(fig) or fig.legends or fig.images or fig.subfigs:
            return False
        if any(not ax.get_visible() for ax in fig.axes):
            return False
        if any(isinstance(a, AxesImage) for ax in fig.axes for a in ax.get_children()):
            return False
        boxes = [ax.bbox for ax in fig.axes]
        if any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :]):
            return False
        return True

    def _project(self) -> None:
        """Project every 3-D axes (:func:`project_3d`)."""
        for ax in self.figure.axes:
            if _is_3d(ax):
                project_3d(ax)

    def _settle(self) -> None:
        """Mark every artist drawn (invisible ones stay stale otherwise and would look changed)."""
        self.figure.patch.stale = False
        for artist in self.figure.texts:
            for part in _parts(artist):
                part.stale = False
        for ax in self.figure.axes:
            for artist in ax.get_children():
                for part in _parts(artist):
                    part.stale = False

    def _front_in_order(self) -> list[Any]:
        """The front artists in the order ``Figure.draw`` paints them: each axes' own, then
        the figure's texts (above every axes)."""
        fig = self.figure
        inside = [a for ax in fig.axes for a in paint_order(ax) if id(a) in self._front]
        texts = sorted(fig.texts, key=attrgetter("zorder"))
        return inside + [t for t in texts if id(t) in self._front]

    def _picture_ready(self) -> None:
        """A new picture made by :meth:`draw` or :meth:`draw_changed` is in the buffer (a
        live canvas sends it). Not called after a plain draw (:meth:`_plain_draw`): the
        canvas' own ``draw`` announces its picture as it always does."""

    def _plain_draw(self) -> None:
        """The figure drawn as any canvas draws it, with nothing kept for a blit."""
        self._background = None
        self._key = None
        super().draw()
        self._settle()

    def draw(self) -> None:
        """Draw the whole figure, keeping the background of the front artists (then
        :meth:`_picture_ready`).

        The front is first widened to every artist painted after a front one that may touch it
        (extents and paint order as they are now), so that painting the background, then the
        front, gives the plain full draw's picture.
        """
        self.last_draw = "full"
        if not self._blit_possible():
            self._plain_draw()
            return
        self._project()
        self._extents = {}
        need = self._close(set(self._front))
        if need is None:
            self._front = set()
            self._plain_draw()
            return
        self._front = need
        # What a legend or text painted over before (:meth:`_paint`) is kept from blits only:
        # one drawn in the background meanwhile may have changed unseen.
        self._painted = {}
        # An axis' tight box stays measured while the axis has not changed (its stale flag,
        # which the draw clears: read it now) and its key holds (:meth:`_axis_box`); a 3-D
        # axes' axes are measured anew (their boxes follow the view).
        for ax in self.figure.axes:
            for axis in ax._axis_map.values():
                if axis.stale or _is_3d(ax):
                    self._axis_boxes.pop(id(axis), None)
        front = self._front_in_order()
        for artist in front:
            artist.set_animated(True)
        try:
            renderer = self.get_renderer()
            renderer.clear()
            self.figure.patch.draw(renderer)
            self._bare = np.asarray(renderer.buffer_rgba()).copy()
            renderer.clear()
            self.figure.draw(renderer)
            self._background = self.copy_from_bbox(self.figure.bbox)
        finally:
            for artist in front:
                artist.set_animated(False)
        self._paint(self._front_in_order())  # the order the draw's projection gave
        self._key = self._state()
        self._regions = {
            id(ax): _region(ax, renderer, self._axis_box)
            for ax in self.figure.axes
            if not _is_3d(ax)  # only 2-D axes are drawn anew alone
        }
        self._settle()
        self._picture_ready()

    def _paint(self, artists: list[Any]) -> None:
        """Paint ``artists`` in order over the buffer. A legend or plain text that has not
        changed since its last painting, where it was then, over the very pixels it was painted
        over then, leaves the very pixels it left then (the same drawing over the same pixels):
        those are put back instead of drawing it again (its text is most of a blit's cost)."""
        renderer = self.get_renderer()
        pixels = np.asarray(renderer.buffer_rgba())
        for artist in artists:
            region = self._memo_region(artist, renderer, pixels.shape)
            if region is None:
                self._painted.pop(id(artist), None)
                artist.draw(renderer)
                continue
            kept = self._painted.get(id(artist))
            below = pixels[region]
            if (
                kept is not None
                and not _changed(artist)
                and kept[0] == region
                and np.array_equal(kept[1], below)
            ):
                pixels[region] = kept[2]
                continue
            before = below.copy()
            artist.draw(renderer)
            # Kept only when it painted where it was measured before (a draw may place it:
            # a title above what it would overlap), measured afresh now.
            self._extents.pop(id(artist), None)
            if self._memo_region(artist, renderer, pixels.shape) == region:
                self._painted[id(artist)] = (region, before, pixels[region].copy())
            else:
                self._painted.pop(id(artist), None)

    def _memo_region(self, artist, renderer, shape) -> tuple[slice, slice] | None:
        """The pixels (rows, columns of the buffer) a legend or plain text paints: its padded
        extent; None for any other artist, or one whose extent matplotlib does not give
        reliably (a text with a box, a shadowed legend, an annotation's arrow, path effects), or
        a legend at ``loc="best"``."""
        if not isinstance(artist, (Legend, Text)) or isinstance(artist, art3d.Text3D):
            return None
        if isinstance(artist, Annotation) or getattr(artist, "shadow", False):
            return None
        if not artist.get_visible() or _placed_by_data(artist):
            return None  # (a legend at "best" finds its place by searching the data: twice)
        if any(part.get_path_effects() for part in _parts(artist)):
            return None  # a stroke or shadow paints beyond the extent
        box = self._extents.get(id(artist))
        if box is None:
            box = self._extents[id(artist)] = _extent(artist, renderer)
        if box is None:
            return None
        rows, columns = _pixels_of(box, shape)
        if rows.start >= rows.stop or columns.start >= columns.stop:
            return None
        return rows, columns

    def _changed_artists(self) -> set[int] | None:
        """The artists (by id) an update changed, each axes' legend at ``loc="best"`` with
        them when anything in its axes changed; None when a change needs a full draw (a
        figure's or an axes' patch, or an axis of a 3-D axes, which ``Axes3D.draw`` paints
        with its panes and grid before the other artists). Found before any projection,
        which marks what it projects changed."""
        if _changed(self.figure.patch):
            return None
        found: set[int] = set()
        for ax in self.figure.axes:
            if _changed(ax.patch):
                return None
            if _is_3d(ax) and any(_changed(axis) for axis in ax._axis_map.values()):
                return None
            order = paint_order(ax)
            changed = [_changed(a) for a in order]
            moved = any(changed)
            for artist, change in zip(order, changed, strict=True):
                if change or (moved and _placed_by_data(artist)):
                    found.add(id(artist))
        for text in self.figure.texts:
            if text.get_visible() and _changed(text):
                found.add(id(text))
        return found

    def _close(self, need: set[int]) -> set[int] | None:
        """``need`` and every other artist painted after (above) one of them in its axes where
        the two may touch; None when a blit cannot give the full draw's picture (a figure text
        that may touch an axes or what its front paints)."""
        renderer = self.get_renderer()
        extents = self._extents

        def extent(artist):
            key = id(artist)
            if key not in extents:
                extents[key] = _extent(artist, renderer)
            return extents[key]

        for ax in self.figure.axes:
            below: list[Any] = []
            for artist in paint_order(ax):
                if not artist.get_visible():
                    continue
                if id(artist) not in need:
                    if not below or not any(
                        _may_touch(f, extent(f), artist, extent(artist)) for f in below
                    ):
                        continue
                    need.add(id(artist))
                below.append(artist)
        # The figure's texts are painted after every axes: each must stay clear of the axes
        # (and of what their front artists paint outside them: an axis in the front, its ticks
        # and labels, within its axes' region); a changed one is in the front already. What
        # is clipped to its axes paints inside the axes' box, which is tested anyway.
        texts = [text for text in self.figure.texts if text.get_visible()]
        if not texts:
            return need
        fronts = []
        for ax in self.figure.axes:
            for artist in paint_order(ax):
                if id(artist) in need:
                    box = extent(artist)
                    if box is None and isinstance(artist, Axis):
                        box = self._region_now(ax)
                    if box is None and artist._fully_clipped_to_axes():
                        continue
                    fronts.append(box)
        boxes = [ax.bbox for ax in self.figure.axes] + fronts
        for text in texts:
            box = extent(text)
            if box is None or any(b is None or b.overlaps(box) for b in boxes):
                return None
        return need

    def _needed_in_front(self, changed: set[int]) -> set[int] | None:
        """The artists a blit must paint: the front, the ``changed`` ones (their extents
        measured anew), and every other one painted after (above) one of these in its axes
        where the two may touch (:meth:`_close`)."""
        for key in changed:
            self._extents.pop(key, None)
        return self._close(set(self._front) | changed)

    def _place_titles(self) -> None:
        """Place each changed title of a 3-D axes as ``Axes.draw`` would (unless its place was
        given: ``set_title(..., y=...)``; ``Axes3D.set_title`` puts it at 0.92, the draw at 1
        or above what it would overlap); a 2-D axes' title stays where it is drawn."""
        renderer = self.get_renderer()
        for ax in self.figure.axes:
            if not _is_3d(ax) or ax._autotitlepos is False:
                continue
            titles = (ax.title, ax._left_title, ax._right_title)
            if any(id(t) in self._front for t in titles) and not _titles_at_top(ax, renderer):
                ax._update_title_position(renderer)

    def _region_now(self, ax):
        """:func:`_region` of an axes, computed once per picture."""
        key = id(ax)
        if key not in self._now:
            self._now[key] = _region(ax, self.get_renderer(), self._axis_box)
        return self._now[key]

    def _axis_box(self, axis):
        """An axis' tight box (its tick labels, label and offset text), measured again only
        when the axis changed (its ``stale`` flag), its view interval or axes box moved, or
        its label changed."""
        key = (
            tuple(axis.get_view_interval()),
            tuple(axis.axes.bbox.bounds),
            self.figure.dpi,
            axis.label.get_text(),
            axis.label.get_fontsize(),
            axis.label.get_visible(),
        )
        kept = self._axis_boxes.get(id(axis))
        if kept is not None and kept[0] == key and not axis.stale:
            return kept[1]
        box = axis.get_tightbbox(self.get_renderer())
        self._axis_boxes[id(axis)] = (key, box)
        return box

    def _limits_changed(self) -> list[Any] | None:
        """The 2-D axes whose view limits alone changed since the background was kept (an
        empty list: none); None when anything else a blit needs changed too (a 3-D axes'
        limits or view among them)."""
        now, kept = self._state(), self._key
        if kept is None or now[:3] != kept[:3] or len(now[3]) != len(kept[3]):
            return None
        changed = []
        for ax, new, old in zip(self.figure.axes, now[3], kept[3], strict=True):
            if new == old:
                continue
            if _is_3d(ax) or new[:1] + new[2:] != old[:1] + old[2:]:
                return None
            changed.append(ax)
        return changed

    def _redraw_regions(self, changed: list[Any]) -> tuple[dict[int, Any], dict[int, Any]] | None:
        """The area to draw anew of each axes in ``changed`` (its painted region before and
        after the change) and every axes' painted region now, when each area is clear of every
        other axes' region and every figure text; None otherwise."""
        renderer = self.get_renderer()
        regions = {id(ax): self._region_now(ax) for ax in self.figure.axes}
        others = [ax for ax in self.figure.axes if ax not in changed]
        texts = [t for t in self.figure.texts if t.get_visible()]
        text_boxes = [_extent(t, renderer) for t in texts]
        if any(box is None for box in text_boxes):
            return None
        for ax in changed:
            old = self._regions.get(id(ax))
            if old is None:
                return None
            area = Bbox.union([old, regions[id(ax)]])
            if any(area.overlaps(regions[id(b)]) for b in others):
                return None
            if any(area.overlaps(box) for box in text_boxes):
                return None
            if any(area.overlaps(regions[id(b)]) for b in changed if b is not ax):
                return None
            regions[id(ax)] = area
        return {id(ax): regions[id(ax)] for ax in changed}, regions

    def _draw_axes_anew(self, changed: list[Any], areas: dict[int, Any]) -> None:
        """Put the bare figure back in each changed axes' area, draw the axes there without
        its front, keep the background again, then paint the front (see the module notes)."""
        renderer = self.get_renderer()
        self.restore_region(self._background)
        pixels = np.asarray(renderer.buffer_rgba())
        for ax in changed:
            region = _pixels_of(areas[id(ax)], pixels.shape)
            pixels[region] = self._bare[region]
            front = [a for a in paint_order(ax) if id(a) in self._front]
            for artist in front:
                artist.set_animated(True)
            try:
                ax.draw(renderer)
            finally:
                for artist in front:
                    artist.set_animated(False)
        self._background = self.copy_from_bbox(self.figure.bbox)
        self._paint(self._front_in_order())

    def draw_changed(self) -> None:
        """Make the picture after an update: a blit when it equals a full draw, else a full draw.

        An artist that changed for the first time, or that a front artist now touches from
        below, joins the front (one full draw); after that its changes are blitted. Axes whose
        limits alone changed are drawn anew in their own regions, the rest blitted.
        """
        self._now = {}
        if self._background is None or not self._blit_possible():
            self.draw()  # the first picture, or one a blit cannot make
            return
        touched = self._changed_artists()
        if touched is None:
            self.draw()
            return
        self._project()
        changed = self._limits_changed()
        if changed is None:
            self._front |= touched  # (what changed now will likely change again)
            self.draw()
            return
        for ax in changed:  # what its artists paint moved with the limits
            for artist in paint_order(ax):
                self._extents.pop(id(artist), None)
            # Its axes (ticks, tick labels) changed with the limits alone, and are drawn anew
            # with the axes: kept out of the front, which every later blit paints, unless an
            # artist below them touches them (:meth:`_close` adds them then).
            for axis in ax._axis_map.values():
                touched.discard(id(axis))
        need = self._needed_in_front(touched)
        if need is None:
            self._front = set()
            self.draw()
            return
        if need != self._front:
            self._front = need
            self.draw()
            return
        self._place_titles()
        if changed:
            found = self._redraw_regions(changed)
            if found is None:
                self.draw()
                return
            areas, regions = found
            titles = [_title_places(ax) for ax in changed]
            self._draw_axes_anew(changed, areas)
            if titles != [_title_places(ax) for ax in changed]:
                self.draw()  # a title the draw moved (its region was measured before)
                return
            self._regions.update({id(ax): regions[id(ax)] for ax in changed})
            self._key = self._state()
            self.last_draw = "axes"
        else:
            self.restore_region(self._background)
            self._paint(self._front_in_order())
            self.last_draw = "blit"
        self._settle()
        self._picture_ready()


class BlittingCanvas(Blitting, FigureCanvasAgg):
    """A plain Agg canvas (no widget) that blits slider steps: the static site's explorers.

    After ``update(**values)``, ``draw_changed()`` leaves in ``buffer_rgba()`` exactly the
    picture a full draw would (most steps by a blit), for the site to encode as a PNG; a
    figure a blit cannot make (a layout engine that places the axes at each draw, images,
    overlapping axes) is drawn in full by ``FigureCanvasAgg.draw``.
    """
