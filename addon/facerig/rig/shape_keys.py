"""The rig's shape keys on the head: added beside the user's, removed by name.

Every key is relative to the mesh's reference key (Basis): the rig was built
on those positions. A mesh without shape keys gets a Basis first, and loses
it again on removal, so the mesh ends exactly as it was.
"""
import numpy as np


def remember_state(head):
    """What adding keys changes: whether there were keys, and which was active."""
    key = head.data.shape_keys
    return {"had_shape_keys": key is not None and len(key.key_blocks) > 0,
            "had_key_animation": key is not None and key.animation_data is not None,
            "active_shape_key_index": head.active_shape_key_index}


def add(head, name, positions, slider=(0.0, 1.0)):
    """Adds a key with these (N, 3) positions; returns its name (Blender's, if taken)."""
    if head.data.shape_keys is None:
        head.shape_key_add(name="Basis", from_mix=False)
    block = head.shape_key_add(name=name, from_mix=False)
    block.slider_min, block.slider_max = slider
    block.data.foreach_set("co", np.ascontiguousarray(positions, dtype=np.float32).ravel())
    block.value = 0.0
    return block.name


def remove(head, names, state):
    """Removes the named keys (and their drivers); then the Basis if the rig added it."""
    key = head.data.shape_keys
    if key is None:
        return
    for name in names:
        block = key.key_blocks.get(name)
        if block is not None:
            block.driver_remove("value")
            head.shape_key_remove(block)
    key = head.data.shape_keys
    if key is not None and not state.get("had_shape_keys", True) and len(key.key_blocks) <= 1:
        head.shape_key_clear()
    key = head.data.shape_keys
    anim = key.animation_data if key is not None else None
    if anim is not None and not state.get("had_key_animation", True) and not anim.drivers and anim.action is None:
        key.animation_data_clear()   # the drivers made it; an empty one would stay behind
    if head.data.shape_keys is not None:
        head.active_shape_key_index = min(state.get("active_shape_key_index", 0),
                                          len(head.data.shape_keys.key_blocks) - 1)
    else:
        head.active_shape_key_index = 0
