"""Many sequences on a Dask cluster: one task per sequence, results in input order.

>>> from distributed import Client                        # doctest: +SKIP
>>> client = Client("tcp://scheduler:8786")               # doctest: +SKIP
>>> results = deformseg.dask.segment_many(client, paths, theta1=0.7)  # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any, Dict, List, Sequence, Union

from . import Input, Segmentation, SegmentationFailure, _check_options, _segment_one


def _task(item: Input, options: Dict[str, Any]) -> Union[Segmentation, SegmentationFailure]:
    return _segment_one(item, dict(options))


def segment_many(
    client: Any, inputs: Sequence[Input], **options: Any
) -> List[Union[Segmentation, SegmentationFailure]]:
    """:func:`deformseg.segment_many` mapped over a ``distributed.Client``: one task per
    input (a path every worker can read, or a ``(vertices, faces)`` pair, which is sent to
    the worker), results in input order, a failing input's exception in its place as a
    :class:`deformseg.SegmentationFailure`. Every worker needs deformseg installed. A bad
    option is raised once, here, before any task is sent."""
    _check_options(options)
    futures = client.map(_task, list(inputs), options=options, pure=False)
    results: List[Union[Segmentation, SegmentationFailure]] = list(client.gather(futures))
    return results
