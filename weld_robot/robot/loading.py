"""Loading a robot description as it comes (URDF or SDF, a ROS package's included) into a plant.

* ``package://NAME/...`` URIs resolve through Drake's PackageMap: the model's own package.xml
  (the nearest one in its folder or a parent), every folder of ``package_paths`` (searched for
  package.xml files, as ROS does), and ``ROS_PACKAGE_PATH``.
* The dynamics never read geometry: :func:`load_arm_plant` parses the model with its
  ``<collision>`` and ``<visual>`` elements removed, so that a plant with a SceneGraph (the
  reference diagram's) does not ask Drake for the convex hull of a collision mesh it cannot read
  (Drake's MakeConvexHull takes .obj, .vtk and .gltf, not a ROS package's .stl).  The first time
  a model's collision geometry is dropped so, one warning line says so.
* A replay needs the visuals (:func:`add_visual_model`): collision elements are dropped (one
  warning line), STL visual meshes are converted to OBJ (a cache folder under the system's temp
  folder), visuals Drake's viewer cannot show (COLLADA .dae) or whose file is missing are dropped
  (one warning line for all of them), and a link left with no visual shows its collision mesh
  instead when that one can be read.
"""
from __future__ import annotations

import hashlib
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import FrameIndex

ET.register_namespace("drake", "http://drake.mit.edu")   # keep drake:rotor_inertia as drake:
SHOWN = (".obj", ".gltf", ".glb", ".vtk")     # mesh files Drake's viewer shows as they are
_warned: set[tuple[str, str]] = set()


def _warn_once(kind: str, model_file: Path, text: str, warn: Callable[[str], None] | None) -> None:
    if (kind, str(model_file)) in _warned:
        return
    _warned.add((kind, str(model_file)))
    (warn or (lambda m: print(m, file=sys.stderr)))(text)


def package_xml_of(model_file: str | Path) -> Path | None:
    """The package.xml of the package ``model_file`` belongs to: the nearest one in its folder or
    a parent folder, or None."""
    for folder in Path(model_file).resolve().parents:
        if (folder / "package.xml").is_file():
            return folder / "package.xml"
    return None


def model_parser(plant: MultibodyPlant, model_file: str | Path, package_paths: Sequence[str | Path] = ()) -> Parser:
    """A Parser for ``plant`` whose PackageMap knows the model's own package (:func:`package_xml_of`),
    the packages under each folder of ``package_paths`` and those of ``ROS_PACKAGE_PATH``.

    Raises:
        ValueError: a package.xml without a <name> or not XML; a package path that is not a folder.
    """
    parser = Parser(plant)
    packages = parser.package_map()
    xml = package_xml_of(model_file)
    if xml is not None:
        try:
            name = (ET.parse(xml).getroot().findtext("name") or "").strip()
        except ET.ParseError as err:
            raise ValueError(f"{xml}: not a package.xml ({err}); it names the package of {model_file}") from None
        if not name:
            raise ValueError(f"{xml}: no <name>: the package of {model_file} cannot be resolved")
        if not packages.Contains(name):
            packages.AddPackageXml(str(xml))
    for folder in package_paths:
        folder = Path(folder)
        if not folder.is_dir():
            raise ValueError(f"package path {folder} is not a folder; a folder holding ROS packages "
                             "(each with its package.xml) expected")
        if (folder / "package.xml").is_file():
            packages.AddPackageXml(str(folder / "package.xml"))
        packages.PopulateFromFolder(str(folder.resolve()))
    if os.environ.get("ROS_PACKAGE_PATH"):
        packages.PopulateFromRosPackagePath()
    return parser


def mesh_path(uri: str, folder: Path, parser: Parser) -> Path | None:
    """Where a model's mesh URI points (package://NAME/REST through the parser's PackageMap,
    file://PATH, or a path relative to the model's folder), or None for an unknown package."""
    if uri.startswith("package://"):
        name, _, rest = uri[len("package://"):].partition("/")
        if not parser.package_map().Contains(name):
            return None
        return Path(parser.package_map().GetPath(name)) / rest
    if uri.startswith("file://"):
        return Path(uri[len("file://"):])
    return folder / uri


def _strip(root: ET.Element, tags: tuple[str, ...]) -> int:
    """Remove every element of ``tags`` from the tree; how many were removed."""
    count = 0
    for parent in root.iter():
        for child in [c for c in parent if c.tag in tags]:
            parent.remove(child)
            count += 1
    return count


def dynamics_text(model_file: Path, warn: Callable[[str], None] | None = None, registered: bool = False) -> str:
    """The model's text without collision and visual elements (module docstring); with
    ``registered`` (a plant with a SceneGraph) one warning line the first time collisions go."""
    root = ET.parse(model_file).getroot()
    collisions = _strip(root, ("collision",))
    _strip(root, ("visual",))
    if collisions and registered:
        _warn_once("collision", model_file, f"warning: {model_file}: its {collisions} collision geometr"
                   f"{'y is' if collisions == 1 else 'ies are'} dropped (the dynamics do not use them)", warn)
    return ET.tostring(root, encoding="unicode")


def stl_to_obj(stl: Path, cache: Path | None = None) -> Path:
    """An OBJ copy of an STL mesh (binary or ASCII), in ``cache`` (default a folder under the
    system's temp folder), named by the STL's content hash."""
    data = stl.read_bytes()
    cache = Path(tempfile.gettempdir()) / "weld_robot_meshes" if cache is None else Path(cache)
    out = cache / f"{stl.stem}-{hashlib.sha256(data).hexdigest()[:16]}.obj"
    if out.is_file():
        return out
    count = int.from_bytes(data[80:84], "little") if len(data) >= 84 else -1
    if count >= 0 and len(data) == 84 + 50 * count:
        rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            count=count, offset=84)
        vertices = rec["v"].reshape(-1, 3).astype(float)
    else:
        words = data.decode("ascii", errors="replace").split()
        vertices = np.array([[float(x) for x in words[i + 1:i + 4]] for i, w in enumerate(words) if w == "vertex"])
    if vertices.size == 0 or vertices.shape[0] % 3:
        raise ValueError(f"{stl}: not an STL mesh (no whole triangles)")
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    lines += [f"f {3 * k + 1} {3 * k + 2} {3 * k + 3}" for k in range(vertices.shape[0] // 3)]
    cache.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(out)
    return out


def _mesh_node(element: ET.Element) -> tuple[ET.Element, ET.Element | None, str] | None:
    """(the mesh element, its SDF <uri> node or None, the URI) of a visual or collision, or None."""
    for mesh in element.iter("mesh"):
        node = mesh.find("uri")
        uri = (mesh.get("filename") if node is None else node.text or "").strip()
        if uri:
            return mesh, node, uri
    return None


def _shown(element: ET.Element, folder: Path, parser: Parser, cache: Path | None) -> tuple[bool, str]:
    """Point a visual's mesh at a file the viewer shows (converting STL); (kept, its URI)."""
    found = _mesh_node(element)
    if found is None:
        return True, ""
    mesh, node, uri = found
    path = mesh_path(uri, folder, parser)
    if path is None or not path.is_file():
        return False, uri
    suffix = path.suffix.lower()
    if suffix == ".stl":
        path = stl_to_obj(path, cache)
    elif suffix not in SHOWN:
        return False, uri
    if node is None:
        mesh.set("filename", path.resolve().as_uri())
    else:
        node.text = path.resolve().as_uri()
    return True, uri


def add_visual_model(parser: Parser, model_file: str | Path, warn: Callable[[str], None] | None = None,
                     cache: Path | None = None) -> list[str]:
    """Add ``model_file`` (URDF or SDF) with its visuals to ``parser``'s plant (module docstring:
    collisions dropped, STL converted, unreadable visuals dropped, a link's collision mesh shown
    in place of its lost visual).  Warnings go through ``warn`` (default stderr), one line each
    for the collisions and the visuals.  Returns the dropped visual URIs."""
    model_file = Path(model_file).resolve()
    root = ET.parse(model_file).getroot()
    dropped = []
    for parent in root.iter():
        visuals = [c for c in parent if c.tag == "visual"]
        collisions = [c for c in parent if c.tag == "collision"]
        kept = 0
        for visual in visuals:
            ok, uri = _shown(visual, model_file.parent, parser, cache)
            if ok:
                kept += 1
            else:
                dropped.append(uri)
                parent.remove(visual)
        for collision in collisions:
            parent.remove(collision)
            if visuals and not kept and _mesh_node(collision) is not None:
                ok, _ = _shown(collision, model_file.parent, parser, cache)
                if ok:
                    collision.tag = "visual"
                    parent.append(collision)
                    kept += 1
    n_col = sum(1 for _ in ET.parse(model_file).getroot().iter("collision"))
    if n_col:
        _warn_once("collision", model_file, f"warning: {model_file}: its {n_col} collision geometr"
                   f"{'y is' if n_col == 1 else 'ies are'} dropped (a replay shows visuals only)", warn)
    if dropped:
        names = ", ".join(Path(u).name for u in dropped[:4]) + (", ..." if len(dropped) > 4 else "")
        _warn_once("visual", model_file, f"warning: {model_file}: {len(dropped)} visual mesh"
                   f"{'' if len(dropped) == 1 else 'es'} missing or not viewable ({names}) dropped; a link "
                   "without a visual shows its collision mesh where it can", warn)
    parser.AddModelsFromString(ET.tostring(root, encoding="unicode"), model_file.suffix.lstrip("."))
    return dropped


def load_arm_plant(model_file: str | Path, plant: MultibodyPlant | None = None, gravity: float | None = None,
                   *, frame: str | None = None, tool=None, package_paths: Sequence[str | Path] = (),
                   warn: Callable[[str], None] | None = None) -> MultibodyPlant:
    """Parse ``model_file`` into ``plant`` (a new continuous plant if None) without its geometry
    (module docstring), weld any free root body to the world, give every unactuated 1-DOF joint an
    actuator (URDFs without transmissions have none), add the ``tool`` on ``frame``
    (weld_robot.robot.tool.add_tool), set |g| if given, and finalise."""
    from weld_robot.robot.tool import add_tool
    model_file = Path(model_file)
    if not model_file.is_file():
        raise ValueError(f"model file {model_file} does not exist")
    plant = MultibodyPlant(0.0) if plant is None else plant
    text = dynamics_text(model_file.resolve(), warn, plant.geometry_source_is_registered())
    parser = model_parser(plant, model_file, package_paths)
    (instance,) = parser.AddModelsFromString(text, model_file.suffix.lstrip(".").lower())[:1]
    children = {int(plant.get_joint(j).child_body().index()) for j in plant.GetJointIndices(instance)}
    for b in plant.GetBodyIndices(instance):
        if int(b) not in children:
            plant.WeldFrames(plant.world_frame(), plant.get_body(b).body_frame())
            break
    actuated = {int(plant.get_joint_actuator(a).joint().index())
                for a in plant.GetJointActuatorIndices()}  # (by instance: empty before Finalize)
    for j in plant.GetJointIndices(instance):
        joint = plant.get_joint(j)
        if joint.num_velocities() == 1 and int(j) not in actuated:
            plant.AddJointActuator(f"{joint.name()}_actuator", joint)
    if frame is not None and not plant.HasFrameNamed(frame):
        names = sorted({plant.get_frame(FrameIndex(i)).name() for i in range(plant.num_frames())})
        raise ValueError(f"frame {frame!r} is not in {model_file}; frames: {', '.join(names)}")
    if tool is not None:
        add_tool(plant, frame, tool)
    if gravity is not None:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -float(gravity)])
    plant.Finalize()
    return plant
