"""The warning robodyn gives when a model loads but differs from an ideal one.

A robot file that the peers of the field load also loads here; what is not physically
consistent, or what robodyn cannot represent, is said once per item as a ModelWarning.
"""

__all__ = ["ModelWarning"]


class ModelWarning(UserWarning):
    """A loaded model has a property the user should know of: a body that is not physically
    consistent, or a part of the file that robodyn reads approximately or not at all. Silence it
    with ``warnings.simplefilter("ignore", robodyn.ModelWarning)``; the loaders' ``strict=True``
    refuses such bodies instead."""
