"""The two values of deploy/dds/topics.yaml the launcher itself needs: the default DDS domain and
the accepted controller ids. Every node reads and checks the whole file with the C++ loader
(scara::dds::load_dds_config); this reader parses it as YAML too (PyYAML), so any layout the C++
loader accepts is accepted here, and it checks the same rules for these two keys.
"""
from . import yaml_files
class DdsConfigError(Exception):
    pass


def load(path):
    """{"domain_id": int, "accepted_controller_ids": [int, ...]}; raises DdsConfigError naming the
    file, the line, the key and the rule."""
    try:
        document = yaml_files.load_file(path)
    except yaml_files.YamlFileError as error:
        raise DdsConfigError(str(error)) from None
    if not isinstance(document, dict):
        raise DdsConfigError(f"{path}: must be a mapping (domain_id, topics, loop, ...)")
    if "domain_id" not in document:
        raise DdsConfigError(f"{path}: 'domain_id': missing")
    domain = document["domain_id"]
    if type(domain) is not int or not 0 <= domain <= 232:
        raise DdsConfigError(f"{yaml_files.where(path, document, 'domain_id')}: 'domain_id': must be in 0..232, "
                             f"got {domain!r}")
    loop = document.get("loop")
    if not isinstance(loop, dict):
        raise DdsConfigError(f"{yaml_files.where(path, document, 'loop')}: 'loop': must be a mapping")
    if "accepted_controller_ids" not in loop:
        raise DdsConfigError(f"{yaml_files.where(path, loop)}: 'loop.accepted_controller_ids': missing")
    ids = loop["accepted_controller_ids"]
    here = yaml_files.where(path, loop, "accepted_controller_ids")
    if not isinstance(ids, list) or not ids:
        raise DdsConfigError(f"{here}: 'loop.accepted_controller_ids': must be a non-empty list of integers")
    for index, item in enumerate(ids):
        if type(item) is not int or not 1 <= item <= 2147483647:
            raise DdsConfigError(f"{here}: 'loop.accepted_controller_ids[{index}]': must be an integer in "
                                 f"1..2147483647, got {item!r}")
        if item in ids[:index]:
            raise DdsConfigError(f"{here}: 'loop.accepted_controller_ids[{index}]': duplicate id {item}")
    return {"domain_id": domain, "accepted_controller_ids": list(ids)}
