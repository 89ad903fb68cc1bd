"""The controller: an empty beside the head holding one custom property per
control and per preset, which the rig's drivers read.

An empty rather than properties on the head itself: the user's custom
properties stay untouched, and the whole rig can be keyed, linked or removed
as one object. It is parented to the head so it travels with it.
"""
import bpy

from . import record


def make(head, collection, properties, name, size):
    """The controller empty with `properties` ([controls.Property]), all at 0."""
    controller = bpy.data.objects.new(name, None)
    controller.empty_display_type = 'CIRCLE'
    controller.empty_display_size = size
    collection.objects.link(controller)
    controller.parent = head
    record.tag(controller, head, "controller")
    for p in properties:
        controller[p.name] = 0.0
        controller.id_properties_ui(p.name).update(
            min=p.minimum, max=p.maximum, soft_min=max(p.minimum, 0.0), soft_max=p.maximum,
            default=0.0, description=p.description)
    return controller


def property_groups(properties):
    """{group: [property name]} in order, for the panel and the record."""
    groups = {}
    for p in properties:
        groups.setdefault(p.group, []).append(p.name)
    return groups
