"""The exception hierarchy: one base, each subclass also a built-in, locations in messages."""

import pytest

from courteous.errors import (
    ConfigError,
    CourteousError,
    InputFileError,
    NetworkError,
    PolicyError,
    SpecError,
)


def test_spec_error_names_file_line_column() -> None:
    e = SpecError("expected ']'", "specs/parking.spec", 12, 7)
    assert str(e) == "specs/parking.spec:12:7: expected ']'"
    assert isinstance(e, CourteousError) and isinstance(e, ValueError)
    assert (e.path, e.line, e.column, e.reason) == ("specs/parking.spec", 12, 7, "expected ']'")


def test_network_error_without_line() -> None:
    assert str(NetworkError("no such file", "x.net.xml")) == "x.net.xml: no such file"
    assert issubclass(NetworkError, InputFileError)


@pytest.mark.parametrize("cls,builtin", [(PolicyError, KeyError), (ConfigError, ValueError)])
def test_builtin_bases(cls: type, builtin: type) -> None:
    assert issubclass(cls, CourteousError) and issubclass(cls, builtin)


def test_policy_error_message_is_not_quoted() -> None:
    assert str(PolicyError("unknown policy 'flow:X:1'")) == "unknown policy 'flow:X:1'"


@pytest.mark.parametrize("text, none, expect", [
    ("a, b ,c", None, ["a", "b", "c"]),
    ("", None, []),
    ("", "no x given", "--x: no x given"),
    (",,", "no x given", "--x: no x given"),
    (",,", None, "--x: empty item in ',,'"),
    ("a,,b", "no x given", "--x: empty item in 'a,,b'"),
    ("a,", None, "--x: empty item in 'a,'"),
])
def test_comma_items(text, none, expect):
    from courteous.errors import ConfigError, comma_items

    if isinstance(expect, list):
        assert comma_items("--x", text, none) == expect
    else:
        with pytest.raises(ConfigError) as err:
            comma_items("--x", text, none)
        assert str(err.value) == expect


def test_argument_parser_errors_are_config_errors():
    from courteous.errors import ArgumentParser, ConfigError

    p = ArgumentParser(prog="prog")
    p.add_argument("--n", type=int)
    with pytest.raises(ConfigError, match="argument --n: invalid int value: 'x'"):
        p.parse_args(["--n", "x"])
