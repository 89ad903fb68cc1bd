"""What the add-on made on a head, kept on the head object.

The record is one JSON string in the head object's custom property
"facerig_rig": the names of the shape keys, vertex groups, modifier and colour
attributes the rig added to the head, the state it changed (did the mesh have
shape keys before, which key was active), and the detection it was placed
from (so "Rebuild rig" can re-enter with edited landmarks). Only what is
named here is ever removed from the head, so a user's own data with a
similar name is safe. Objects and Actions the rig made are found by their
tags instead (`tag`, `tagged`), which survive renaming.

JSON rather than nested ID properties: one value the user cannot half-edit,
and it survives save, undo and linking unchanged.
"""
import json

import bpy

KEY = "facerig_rig"
VERSION = 1
PART = "facerig_part"     # on objects and Actions the rig made: what it is
HEAD = "facerig_head"     # ... and which head it belongs to (an ID pointer)


def read(head):
    """The head's record (a dict), or None when it carries no rig."""
    text = head.get(KEY)
    if not isinstance(text, str):
        return None
    try:
        record = json.loads(text)
    except ValueError:
        return None
    return record if isinstance(record, dict) and record.get("version") == VERSION else None


def write(head, record):
    record = dict(record, version=VERSION)
    head[KEY] = json.dumps(record, separators=(",", ":"))


def clear(head):
    if KEY in head.keys():
        del head[KEY]


def tag(datablock, head, part):
    """Marks an object or Action as the rig's `part` for `head`."""
    datablock[PART] = part
    datablock[HEAD] = head


def belongs(datablock, head):
    return PART in datablock.keys() and datablock.get(HEAD) == head


def tagged(head, collection=None):
    """{part: [datablock]} of the objects and Actions the rig made for head."""
    found = {}
    for block in list(collection if collection is not None else bpy.data.objects) + list(bpy.data.actions):
        if belongs(block, head):
            found.setdefault(block[PART], []).append(block)
    return found
