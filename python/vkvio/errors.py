# SPDX-License-Identifier: BSD-3-Clause
"""The exceptions of the vkvio package.

Every error the C++ library raises is a :class:`vkvio.Error` (a ``ValueError``) carrying the
library's one-line message, which names the file, field or argument and what was expected. The
Python layer raises it as the subclass that says which step failed, so callers can tell a bad
calibration from a bad frame without parsing messages::

    try:
        odometry.push_frames(t_ns, images)
    except vkvio.OrderError as e:      # a timestamp going backwards, a frame before any IMU
        ...
    except vkvio.InputError as e:      # a wrong shape, dtype, stride or count of images
        ...
"""
from __future__ import annotations

import contextlib
from typing import Iterator, Type

from ._vkvio import Error

__all__ = ["Error", "CalibrationError", "ConfigError", "DatasetError", "InputError", "OrderError",
           "PipelineError", "BatchError"]

Error.__doc__ = ("The library's error (a ValueError): its one-line message names the file, field or argument and what "
                 "was expected. Every vkvio exception is one; the subclasses say which step failed.")


class CalibrationError(Error):
    """A calibration file, dict or set of arrays that cannot be used (the message names the field)."""


class ConfigError(Error):
    """A config file, preset or frontend that cannot be set up (includes "no usable Vulkan device")."""


class DatasetError(Error):
    """A dataset folder or bag that cannot be opened or read (the message names the file)."""


class InputError(Error):
    """Data pushed into the pipeline that is malformed: a wrong shape, dtype, stride, count or value."""


class OrderError(InputError):
    """Input out of order: a timestamp not after the previous one, or a frame before any IMU sample."""


class PipelineError(Error):
    """The pipeline failed while processing (a frontend or backend thread, the GPU)."""


class BatchError(Error):
    """A batch (Dask) run that cannot start: an unreachable scheduler, an unusable grid."""


@contextlib.contextmanager
def raised_as(kind: Type[Error]) -> Iterator[None]:
    """Re-raises a plain library Error as `kind`, keeping its message (subclasses pass unchanged)."""
    try:
        yield
    except Error as error:
        if type(error) is not Error:
            raise
        raise kind(str(error)) from None
