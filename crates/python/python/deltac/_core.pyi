"""The compiled half of deltac (private): every public name is re-exported by ``deltac``."""

import os
from typing import Any, Dict, List, Mapping, Union

from deltac import *  # noqa: F401,F403

def records(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
            base_dir: Union[str, "os.PathLike[str]"]) -> List[Dict[str, Any]]: ...
def run_dir(config: Union[str, "os.PathLike[str]", Mapping[str, Any]],
            base_dir: Union[str, "os.PathLike[str]"],
            out: Union[str, "os.PathLike[str]"]) -> str: ...
