"""One way to load robot models: package:// URIs resolve through the model's own package.xml
(weld_robot.robot.kinematics.model_parser), for the arm's plant and for a plant with geometry
(what the animation parses)."""
import pytest
from pydrake.geometry import Role
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from weld_robot.robot.kinematics import load_arm_plant, model_parser, package_xml_of

URDF = """<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="package://tiny_pkg/meshes/box.obj"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
"""
OBJ = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"


@pytest.fixture
def package(tmp_path):
    root = tmp_path / "tiny_pkg"
    (root / "meshes").mkdir(parents=True)
    (root / "urdf").mkdir()
    (root / "meshes" / "box.obj").write_text(OBJ)
    (root / "urdf" / "tiny.urdf").write_text(URDF)
    (root / "package.xml").write_text('<?xml version="1.0"?>\n<package format="2"><name>tiny_pkg</name>'
                                      "<version>0.0.1</version></package>\n")
    return root


def test_the_models_package_xml_is_found_in_a_parent_folder(package):
    assert package_xml_of(package / "urdf" / "tiny.urdf") == (package / "package.xml").resolve()


def test_package_uris_resolve_for_the_arm_and_for_geometry(package):
    model = package / "urdf" / "tiny.urdf"
    plant = load_arm_plant(model)
    assert plant.num_positions() == 1 and plant.num_actuators() == 1
    builder = DiagramBuilder()
    vis, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)       # as the animation's plant
    model_parser(vis, model).AddModels(str(model))
    vis.Finalize()
    arm = vis.GetBodyByName("arm")
    assert len(vis.GetVisualGeometriesForBody(arm)) == 1
    inspector = scene_graph.model_inspector()
    assert inspector.NumGeometriesWithRole(Role.kIllustration) == 1


def test_without_package_xml_the_uri_is_refused(package):
    (package / "package.xml").unlink()
    builder = DiagramBuilder()
    vis, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    with pytest.raises(Exception, match="tiny_pkg"):
        model_parser(vis, package / "urdf" / "tiny.urdf").AddModels(str(package / "urdf" / "tiny.urdf"))


def test_a_package_xml_without_a_name_is_one_clear_error(package):
    (package / "package.xml").write_text("<package/>")
    with pytest.raises(ValueError, match="no <name>"):
        load_arm_plant(package / "urdf" / "tiny.urdf")


def test_a_missing_visual_mesh_is_dropped_with_one_warning(package):
    """The mesh file is gone: the plant with geometry (the animation's) still loads, without that
    visual, and one line names the mesh; the arm's own plant never reads it."""
    from weld_robot.robot.kinematics import add_visual_model
    (package / "meshes" / "box.obj").unlink()
    model = package / "urdf" / "tiny.urdf"
    assert load_arm_plant(model).num_positions() == 1
    builder = DiagramBuilder()
    vis, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    lines = []
    dropped = add_visual_model(model_parser(vis, model), model, warn=lines.append)
    vis.Finalize()
    assert dropped == ["package://tiny_pkg/meshes/box.obj"] and len(lines) == 1 and "box.obj" in lines[0]
    assert len(vis.GetVisualGeometriesForBody(vis.GetBodyByName("arm"))) == 0


def test_present_meshes_load_through_the_visual_model(package):
    from weld_robot.robot.kinematics import add_visual_model
    model = package / "urdf" / "tiny.urdf"
    builder = DiagramBuilder()
    vis, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    assert add_visual_model(model_parser(vis, model), model) == []
    vis.Finalize()
    assert scene_graph.model_inspector().NumGeometriesWithRole(Role.kIllustration) == 1
