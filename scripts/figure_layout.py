"""Layout rules shared by the gaitopt figures, and the check that a drawn figure keeps them.

The rules (figures.py, fig2_profiles.py and `gaitopt plot` follow them; check_layout tests them):

1. The saved figure is the checked figure. Each figure has a fixed size in inches and a fixed dpi,
   is laid out by matplotlib's constrained layout, and is saved without `bbox_inches="tight"`, which
   would crop or grow it after the check.
2. No legend covers data. A legend sits outside the axes (to their right or below them), where
   constrained layout makes room for it; check_layout asserts that no legend's box meets a visible
   line segment, marker, patch outline or image / mesh cell of any axes, in display coordinates.
3. Every text lies inside the figure: titles, axis and tick labels, legend entries, annotations;
   a text placed on the data (an annotation) lies inside its axes. An annotation is anchored in
   axes-fraction coordinates and aligned toward the inside of the axes, so that it cannot run off
   an edge whatever the data range.
4. Every axis names its quantity and its unit (m = g = l_max = 1: forces in body weights m g,
   lengths in l_max, times in sqrt(l_max / g)).
5. A time axis over one step shows the stance and the flight. Where the stance is too short to see
   on the whole step (the impulsive run: 1e-3 of a step of ~0.3), the axis is broken in two: the
   stance on its own scale, then the whole step.
6. One colour per gait in every figure (COLOURS).
7. No label sits on a line. A text placed on the data (a region label, an annotation) keeps its
   box (its characters and its background box, not an annotation's arrow) off every drawn line of
   its axes (boundary curves, profiles, reference lines); place_clear picks such a place among
   candidates. check_layout asserts it.
8. No text cites a section of the documentation ("docs/...", "S2b", "T11", "§"): legends and labels
   say what they show in plain words. check_layout asserts it.
"""
import math
import re

import numpy as np
from matplotlib.collections import Collection, QuadMesh
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.path import Path
from matplotlib.spines import Spine
from matplotlib.text import Text
from matplotlib.transforms import Bbox

COLOURS = {"walking": "#4a7fc1", "pendular_running": "#9b6fc4", "impulsive_running": "#d9534f",
           "other": "#b0b0b0", "": "#ffffff", "spring_mass_running": "#3c9a5f", "grounded_running": "#e0a030"}
NAMES = {"walking": "inverted-pendulum walking", "pendular_running": "pendular running",
         "impulsive_running": "impulsive running", "other": "other", "": "not converged",
         "spring_mass_running": "spring-mass running", "grounded_running": "grounded spring-mass running"}

# Slack of the checks in display pixels: anti-aliasing, not layout.
_SLACK = 0.5


def save(fig, path, dpi):
    """Saves `fig` to `path` through a temporary file in the same directory and a rename."""
    import matplotlib.pyplot as plt
    import os

    root, ext = os.path.splitext(path)
    tmp = f"{root}.tmp{os.getpid()}{ext}"
    try:
        fig.savefig(tmp, dpi=dpi)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
        plt.close(fig)


def _region(legend_box, artist):
    """The part of legend_box where `artist` can be seen (its clip box), or None."""
    if not artist.get_clip_on() or artist.get_clip_box() is None:
        return legend_box
    return Bbox.intersection(legend_box, artist.get_clip_box())


def _runs(vertices):
    """The NaN-free runs of a polyline (matplotlib draws a gap at a NaN)."""
    bad = ~np.isfinite(vertices).all(axis=1)
    start = 0
    for i in list(np.flatnonzero(bad)) + [len(vertices)]:
        if i - start >= 1:
            yield vertices[start:i]
        start = i + 1


def _inside(points, box, pad=0.0):
    return ((points[:, 0] >= box.x0 - pad) & (points[:, 0] <= box.x1 + pad) & (points[:, 1] >= box.y0 - pad) &
            (points[:, 1] <= box.y1 + pad))


def _line_hits(line, box, dpi):
    """Whether the drawn segments or markers of a Line2D meet `box` (display coordinates)."""
    vertices = line.get_transform().transform(line.get_xydata())
    if line.get_linestyle() not in ("None", "", " ") and line.get_linewidth() > 0:
        for run in _runs(vertices):
            if len(run) == 1 and _inside(run, box).any():
                return True
            if len(run) > 1 and Path(run).intersects_bbox(box, filled=False):
                return True
    if line.get_marker() not in (None, "None", "", " "):
        radius = 0.5 * line.get_markersize() * dpi / 72.0
        finite = vertices[np.isfinite(vertices).all(axis=1)]
        if _inside(finite, box, pad=radius).any():
            return True
    return False


def _mesh_hits(mesh, box):
    """Whether a cell of a QuadMesh (pcolormesh) meets `box` with positive area."""
    corners = mesh.get_coordinates()  # (rows + 1, columns + 1, 2), data coordinates
    shape = corners.shape
    display = mesh.get_transform().transform(corners.reshape(-1, 2)).reshape(shape)
    quads = np.stack([display[:-1, :-1], display[1:, :-1], display[:-1, 1:], display[1:, 1:]])
    lo, hi = quads.min(axis=0), quads.max(axis=0)
    overlap = ((np.minimum(hi[..., 0], box.x1) - np.maximum(lo[..., 0], box.x0) > _SLACK) &
               (np.minimum(hi[..., 1], box.y1) - np.maximum(lo[..., 1], box.y0) > _SLACK))
    return bool(overlap.any())


def _collection_hits(collection, box):
    """Whether a path of a collection (scatter markers, fills) meets `box`."""
    offsets = collection.get_offsets()
    paths = collection.get_paths()
    transform = collection.get_transform()
    if len(offsets) and collection.get_offset_transform() is not None:
        points = collection.get_offset_transform().transform(offsets)
        sizes = collection.get_sizes() if hasattr(collection, "get_sizes") else []
        radius = math.sqrt(max(sizes)) / 2 * collection.figure.dpi / 72.0 if len(sizes) else 0.0
        return bool(_inside(points, box, pad=radius).any())
    return any(transform.transform_path(p).intersects_bbox(box, filled=True) for p in paths)


def _data_hits(ax, legend_box, dpi):
    """Names of the data artists of `ax` that are visible inside legend_box."""
    hits = []
    for artist in ax.get_children():
        if not artist.get_visible():
            continue
        if not isinstance(artist, (Line2D, Collection, Patch)) or isinstance(artist, Spine) or artist is ax.patch:
            continue
        if isinstance(artist, Patch) and artist.axes is not ax:
            continue
        region = _region(legend_box, artist)
        if region is None or region.width <= _SLACK or region.height <= _SLACK:
            continue
        if isinstance(artist, Line2D):
            hit = _line_hits(artist, region, dpi)
        elif isinstance(artist, QuadMesh):
            hit = _mesh_hits(artist, region)
        elif isinstance(artist, Collection):
            hit = _collection_hits(artist, region)
        else:
            outline = artist.get_transform().transform_path(artist.get_path())
            hit = outline.intersects_bbox(region, filled=artist.get_fill())
        if hit:
            hits.append(f"{type(artist).__name__} '{artist.get_label()}'")
    return hits


def text_box(text, renderer):
    """The display box of a text's characters and of its background box, without an annotation's arrow."""
    from matplotlib.text import Annotation

    if isinstance(text, Annotation):
        text.update_positions(renderer)
    box = Text.get_window_extent(text, renderer)
    patch = text.get_bbox_patch()
    if patch is not None:
        text.update_bbox_position_size(renderer)
        box = Bbox.union([box, patch.get_window_extent(renderer)])
    return box


def lines_under(ax, box, dpi):
    """Labels of the visible lines (Line2D) of `ax` whose drawn segments or markers meet `box`."""
    hits = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        region = _region(box, line)
        if region is None or region.width <= _SLACK or region.height <= _SLACK:
            continue
        if _line_hits(line, region, dpi):
            hits.append(line.get_label())
    return hits


def place_clear(ax, text, candidates, **kwargs):
    """ax.annotate(text, ...) with its text (or the first of a list of wordings, longest first, that
    fits somewhere) at the first of `candidates` (each a dict of annotate's
    keywords, e.g. xytext and ha, added to `kwargs`) whose box lies inside `ax` (rule 3) and meets
    no line of it (rule 7), or at the last candidate if none does. Lays the figure out first (a draw): call it once the
    axes hold all their lines and limits. Returns the Annotation."""
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    note = None
    for wording in [text] if isinstance(text, str) else text:
        for candidate in candidates:
            if note is not None:
                note.remove()
            note = ax.annotate(wording, **{**kwargs, **candidate})
            note.set_in_layout(False)  # inside its axes (rule 3): the layout needs no room for it
            box = text_box(note, renderer)
            inside = (box.x0 >= ax.bbox.x0 - _SLACK and box.y0 >= ax.bbox.y0 - _SLACK and
                      box.x1 <= ax.bbox.x1 + _SLACK and box.y1 <= ax.bbox.y1 + _SLACK)
            if inside and not lines_under(ax, box, fig.dpi):
                return note
    return note


# Text citing a section of the documentation: a docs/ path, a section or table number like S2b,
# S21 or T11, or a section sign.
DOC_CITATION = re.compile(r"docs/|\b[ST]\d+[a-z]?\b|§")


def _axis_texts(fig):
    """The Text artists owned by an Axis (tick labels, axis label, offset): checked through the
    axis's own tight box, which counts only the tick labels actually drawn."""
    owned = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            owned.update(id(t) for t in axis.findobj(Text))
    return owned


def check_layout(fig):
    """Draws `fig` and returns the broken layout rules as a list of one-line problems (empty: all kept).

    Checks rule 2 (no legend's box meets visible data of any axes), rule 3 (every drawn text and
    every axis with its tick labels lies inside the figure, every annotation inside its axes) and
    rule 7 (no text on the data meets a line of its axes), in display coordinates, and rule 8 (no
    text cites a section of the documentation)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    problems = []
    frame = fig.bbox
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            for hit in _data_hits(ax, box, fig.dpi):
                problems.append(f"legend at {_fmt(box)} covers {hit} of axes '{ax.get_title() or ax.get_label()}'")

    def outside(box):
        return (box.x0 < frame.x0 - _SLACK or box.y0 < frame.y0 - _SLACK or box.x1 > frame.x1 + _SLACK or
                box.y1 > frame.y1 + _SLACK)

    for ax in fig.axes:
        for text in ax.texts:  # annotations and labels placed on the data
            box = text.get_window_extent(renderer)
            if text.get_visible() and (box.x0 < ax.bbox.x0 - _SLACK or box.y0 < ax.bbox.y0 - _SLACK or
                                       box.x1 > ax.bbox.x1 + _SLACK or box.y1 > ax.bbox.y1 + _SLACK):
                problems.append(f"text '{text.get_text()[:40]}' at {_fmt(box)} leaves its axes {_fmt(ax.bbox)}")
            if text.get_visible() and text.get_text().strip():
                box = text_box(text, renderer)
                for hit in lines_under(ax, box, fig.dpi):
                    problems.append(f"text '{text.get_text()[:40]}' at {_fmt(box)} lies on the line '{hit}' of "
                                    f"axes '{ax.get_title() or ax.get_label()}'")
    for text in fig.findobj(Text):
        if text.get_visible() and DOC_CITATION.search(text.get_text()):
            problems.append(f"text '{text.get_text()[:60]}' cites the documentation")
    owned = _axis_texts(fig)
    for text in fig.findobj(Text):
        if id(text) in owned or not text.get_visible() or not text.get_text().strip():
            continue
        box = text.get_window_extent(renderer)
        if outside(box):
            problems.append(f"text '{text.get_text()[:40]}' at {_fmt(box)} is not inside the figure {_fmt(frame)}")
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            box = axis.get_tightbbox(renderer)
            if box is not None and outside(box):
                problems.append(f"{axis.axis_name}-axis of '{ax.get_title() or ax.get_label()}' at {_fmt(box)} "
                                f"is not inside the figure {_fmt(frame)}")
    return problems


def _fmt(box):
    return f"({box.x0:.0f}, {box.y0:.0f})-({box.x1:.0f}, {box.y1:.0f}) px"
