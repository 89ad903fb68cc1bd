"""The controller's properties and what each rig channel sums of them (pure, no bpy).

A channel is one thing the rig moves: a muscle's shape key, the jaw (degrees)
or a blink (0 open .. 1 closed). Each channel is driven by a linear sum of
controller properties: its own direct control (the muscle, "jaw",
"blink_L"/"blink_R") plus every preset slider times what that preset gives
the channel. What a preset gives comes from the native core (`rig.pose`), so
the presets' control grammar lives in one place.
"""
import math
from dataclasses import dataclass

JAW, BLINK_L, BLINK_R = "jaw", "blink_L", "blink_R"


@dataclass(frozen=True)
class Property:
    name: str
    group: str            # "preset", "muscle", "jaw", "blink"
    minimum: float
    maximum: float
    description: str


def _muscle_channel(i):
    return ("muscle", i)


def _preset_property_name(preset, taken):
    name = preset["name"]
    return name if name not in taken else "preset_" + name


def _is_just_the_control(preset, name):
    """A preset that only sets the control of its own name (blink_L = 1) is that control."""
    return preset["controls"] == {name: 1.0}


def layout(rig, presets):
    """(properties [Property], terms {channel: [(coefficient, property name)]}).

    Channels: ("muscle", i) in rig.muscle_names order, "jaw" (degrees),
    "blink_L", "blink_R". Presets with no controls (neutral) get no property.
    """
    properties, terms = [], {}

    def add_term(channel, coefficient, prop):
        if abs(coefficient) > 1e-9:
            terms.setdefault(channel, []).append((coefficient, prop))

    direct = {}
    for i, muscle in enumerate(rig.muscle_names):
        properties.append(Property(muscle, "muscle", -1.0, 2.0, "Contraction of %s (0 relaxed, 1 full)" % muscle))
        direct[muscle] = _muscle_channel(i)
    properties.append(Property(JAW, "jaw", -10.0, 45.0, "Jaw opening in degrees about the hinge axis"))
    properties.append(Property(BLINK_L, "blink", 0.0, 1.0, "Left eye closed (1) or open (0)"))
    properties.append(Property(BLINK_R, "blink", 0.0, 1.0, "Right eye closed (1) or open (0)"))
    direct.update({JAW: JAW, BLINK_L: BLINK_L, BLINK_R: BLINK_R})
    for prop, channel in direct.items():
        add_term(channel, 1.0, prop)

    taken = set(direct)
    for preset in presets:
        if not preset["controls"] or _is_just_the_control(preset, preset["name"]) and preset["name"] in direct:
            continue
        prop = _preset_property_name(preset, taken)
        taken.add(prop)
        properties.append(Property(prop, "preset", 0.0, 1.0, preset.get("about") or prop))
        pose = rig.pose(preset["controls"])
        for i, c in enumerate(pose["contractions"]):
            add_term(_muscle_channel(i), float(c), prop)
        add_term(JAW, math.degrees(pose["jaw"]), prop)
        add_term(BLINK_L, pose["blink_L"], prop)
        add_term(BLINK_R, pose["blink_R"], prop)
    return properties, terms
