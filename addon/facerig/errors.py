"""The one exception type the add-on raises for problems a user can fix."""


class FaceRigError(ValueError):
    """Bad input or a missing native module; the message is meant for users."""
