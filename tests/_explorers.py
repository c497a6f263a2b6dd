"""Every explorer of the lessons declared with ``explorer(setup, ...)``, for the tests that take
them all (live in ``test_viz_explorer.py``, on the site in ``test_viz_site_blit.py``), and the
scan of the lessons' picture modules that proves the list complete."""

import ast
from pathlib import Path

from motionlib import coaster
from motionlib.viz import arclength as l2
from motionlib.viz import easing as l5
from motionlib.viz import interpolation as l1
from motionlib.viz import paths as l4
from motionlib.viz import rotation as l3

MODULES = {"l1": l1, "l2": l2, "l3": l3, "l4": l4, "l5": l5}

#: Every explorer declared with ``explorer(setup, ...)``, by module and name (a variant after
#: ``-``), made with the arguments the lessons use where it needs some.
EXPLORERS = {
    "l1.bernstein_explorer": l1.bernstein_explorer,
    "l1.curve_explorer": lambda: l1.curve_explorer("bezier"),
    "l1.curve_explorer-polyline": lambda: l1.curve_explorer("polyline"),
    "l1.hermite_explorer": l1.hermite_explorer,
    "l1.de_casteljau_explorer": l1.de_casteljau_explorer,
    "l1.catmull_rom_explorer": l1.catmull_rom_explorer,
    "l1.kochanek_bartels_explorer": l1.kochanek_bartels_explorer,
    "l1.blended_parabolas_explorer": l1.blended_parabolas_explorer,
    "l1.bspline_explorer": l1.bspline_explorer,
    "l1.nurbs_explorer": l1.nurbs_explorer,
    "l1.multiplicity_explorer": l1.multiplicity_explorer,
    "l2.gauss_explorer": l2.gauss_explorer,
    "l2.table_explorer": l2.table_explorer,
    "l2.tolerance_explorer": l2.tolerance_explorer,
    "l2.inverse_explorer": l2.inverse_explorer,
    "l3.euler_explorer": l3.euler_explorer,
    "l3.quaternion_explorer": l3.quaternion_explorer,
    "l3.flight_explorer": l3.flight_explorer,
    "l3.interpolation_speed_explorer": l3.interpolation_speed_explorer,
    "l4.frame_explorer": l4.frame_explorer,
    "l4.lean_explorer": l4.lean_explorer,
    "l4.banking_explorer": l4.banking_explorer,
    "l4.flight_explorer": l4.flight_explorer,
    "l4.smoothing_explorer": l4.smoothing_explorer,
    "l4.path_editor": l4.path_editor,
    "l4.ride_explorer": lambda: l4.ride_explorer(
        coaster.Ride(coaster.closed_track(l4.COASTER_POINTS))
    ),
    "l5.cubic_explorer": l5.cubic_explorer,
    "l5.sinusoidal_pieces_explorer": l5.sinusoidal_pieces_explorer,
    "l5.constant_acceleration_explorer": l5.constant_acceleration_explorer,
    "l5.ease_explorer": l5.ease_explorer,
    "l5.velocity_explorer": l5.velocity_explorer,
    "l5.position_time_explorer": l5.position_time_explorer,
}


def declared_explorers() -> set[str]:
    """The public functions of the lessons' picture modules that call ``explorer(...)``,
    directly or through another function of their module (read from their source)."""
    found = set()
    for short, module in MODULES.items():
        tree = ast.parse(Path(module.__file__).read_text())
        functions = {node.name: node for node in tree.body if isinstance(node, ast.FunctionDef)}

        def called(function):
            return {
                node.func.id
                for node in ast.walk(function)
                if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            }

        calling = {"explorer"}
        while True:
            more = {name for name, f in functions.items() if called(f) & calling} - calling
            if not more:
                break
            calling |= more
        found |= {f"{short}.{name}" for name in calling & set(functions) if name[0] != "_"}
    return found
