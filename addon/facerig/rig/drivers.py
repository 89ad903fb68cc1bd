"""Drivers that read the controller's properties.

Expressions are kept "simple" in Blender's sense (arithmetic, abs, clamp,
radians), so they run without "Auto Run Python Scripts": a studio that
distrusts scripts still gets a working rig. Variables are named v0, v1, ...
because Blender keeps at most 255 characters of an expression.
"""
MAX_EXPRESSION = 255


def linear_sum(coefficients, first=0):
    """'v0 + 0.3*v1 - 2*v2' for coefficients [1, 0.3, -2] (variable first + k is v<first + k>)."""
    text = ""
    for k, c in enumerate(coefficients, first):
        term = "v%d" % k if abs(c) == 1.0 else "%.5g*v%d" % (abs(c), k)
        if not text:
            text = "-" + term if c < 0 else term
        else:
            text += (" - " if c < 0 else " + ") + term
    return text or "0"


def add(owner, data_path, index, expression, properties, controller):
    """Drives owner.data_path[index] by expression over controller["prop"] named v0, v1, ..."""
    if len(expression) > MAX_EXPRESSION:
        raise ValueError("driver expression too long (%d characters): %s..." % (len(expression), expression[:60]))
    curve = owner.driver_add(data_path, index) if index >= 0 else owner.driver_add(data_path)
    for modifier in list(curve.modifiers):
        curve.modifiers.remove(modifier)
    driver = curve.driver
    driver.type = 'SCRIPTED'
    for k, prop in enumerate(properties):
        variable = driver.variables.new()
        variable.name = "v%d" % k
        variable.type = 'SINGLE_PROP'
        target = variable.targets[0]
        target.id_type = 'OBJECT'
        target.id = controller
        target.data_path = '["%s"]' % prop
    driver.expression = expression
    return curve
