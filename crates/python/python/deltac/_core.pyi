"""The compiled half of deltac (private): run-file tables through the CLI's resolve/evaluate."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

__version__: str

_Table = Optional[Tuple[Sequence[float], Sequence[float]]]
_Record = Dict[str, Union[None, float, int, str]]
_Params = Tuple[float, float, float, float, float, float]

def plan(config: Mapping[str, Any], base_dir: Union[str, "os.PathLike[str]"],
         initial_table: _Table = ..., final_table: _Table = ...) -> List[_Record]: ...
def records(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
            base_dir: Union[str, "os.PathLike[str]"], initial_table: _Table = ...,
            final_table: _Table = ...) -> List[_Record]: ...
def run_dir(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
            base_dir: Union[str, "os.PathLike[str]"],
            out: Union[str, "os.PathLike[str]"]) -> str: ...
def growth(params: _Params, z: Sequence[float]) -> List[float]: ...
def watson_rescaling(params: _Params, delta: Sequence[float], sigma: Sequence[float],
                     z: Sequence[float], mean: bool) -> List[float]: ...
