"""The add-on enables, registers its sidebar tab, operators and Object.corrode, and re-registers."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import addon_utils  # noqa: E402
import bpy  # noqa: E402


def test_enabled_in_preferences():
    name = ct.module_name()
    assert name == "corrode" or name.startswith("bl_ext."), name
    assert ct.package().__name__ == name


def test_sidebar_tab_panels():
    for idname, label in (("CORRODE_PT_environment", "Environment"), ("CORRODE_PT_fields", "Fields"),
                          ("CORRODE_PT_simulation", "Simulation"), ("CORRODE_PT_weights", "Tendency Weights")):
        panel = getattr(bpy.types, idname, None)
        assert panel is not None, f"{idname} is not registered"
        assert panel.bl_space_type == 'VIEW_3D' and panel.bl_region_type == 'UI'
        assert panel.bl_category == "Corrode", panel.bl_category
        assert panel.bl_label == label


def test_operators_registered():
    for op in ("compute_fields", "simulate", "current_add", "current_remove", "current_arrow_add",
               "weights_preset", "preview", "rust_material", "history_show"):
        rna = getattr(bpy.ops.corrode, op).get_rna_type()
        assert rna.identifier.startswith("CORRODE_OT_"), rna.identifier
    for cls in (bpy.types.CORRODE_OT_compute_fields, bpy.types.CORRODE_OT_simulate):
        assert {'REGISTER', 'UNDO'} <= set(cls.bl_options), cls.bl_options


def test_object_settings_defaults():
    obj = ct.torus()
    settings = obj.corrode
    assert settings.seed == 0 and settings.up_axis == 'POS_Z'
    assert len(settings.currents) == 0
    assert settings.curvature_radius == 0.0 and settings.max_accessibility == 0.0
    assert settings.preview == "rust_field_curvature_max", settings.preview
    kwargs = settings.to_sim_kwargs()
    assert kwargs["up"] == (0.0, 0.0, 1.0) and kwargs["curvature_radius"] is None
    bpy.ops.corrode.current_add()
    assert len(settings.currents) == 1
    assert abs(settings.to_sim_kwargs()["currents"][0]["spread"] - 15.0) < 1e-4
    bpy.ops.corrode.current_remove()
    assert len(settings.currents) == 0


def test_removing_a_list_item_keeps_the_selection_on_its_neighbour():
    obj = ct.torus()
    settings = obj.corrode
    for items, index, add, remove in (("currents", "active_current", bpy.ops.corrode.current_add, bpy.ops.corrode.current_remove),
                                      ("partners", "active_partner", bpy.ops.corrode.partner_add, bpy.ops.corrode.partner_remove)):
        for _ in range(3):
            add()
        collection = getattr(settings, items)
        assert len(collection) == 3 and getattr(settings, index) == 2, (items, len(collection))
        setattr(settings, index, 1)
        if items == "currents":
            names = [c.name for c in collection]
        remove()  # the middle one: the one after it moves up and stays selected
        assert len(collection) == 2 and getattr(settings, index) == 1, (items, getattr(settings, index))
        if items == "currents":
            assert [c.name for c in collection] == [names[0], names[2]], [c.name for c in collection]
        remove()  # the last one: the selection falls back to the one before
        assert len(collection) == 1 and getattr(settings, index) == 0
        remove()
        assert len(collection) == 0 and getattr(settings, index) == 0
        assert not remove.poll(), f"{items}: removing from an empty list should not be offered"


def test_disable_and_enable_again():
    name = ct.module_name()
    addon_utils.disable(name, default_set=False)
    assert not hasattr(bpy.types, "CORRODE_PT_fields"), "panel still registered after disable"
    assert not hasattr(bpy.types.Object, "corrode")
    addon_utils.enable(name, default_set=False)
    assert hasattr(bpy.types, "CORRODE_PT_fields")
    assert hasattr(bpy.types.Object, "corrode")


def test_sim_importable_without_bpy_state():
    sim = ct.submodule("sim")
    assert tuple(sim.RUST_TYPES) == ("magnetite", "hematite", "blister", "deposit", "pit", "crack")
    naming = ct.submodule("blender.naming")
    assert naming.RUST_TYPES == tuple(sim.RUST_TYPES), "naming.RUST_TYPES is out of step with sim"


ct.main(globals())
