"""The XML of the exported FMU: ``modelDescription.xml`` (FMI 2.0 or 3.0) from its variables
(`adaptfuzz.export.fmu_variables`), and FMI 3.0's ``buildDescription.xml``."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

__all__ = ["model_description2", "model_description3", "build_description3"]


def _num(x) -> str:
    return f"{float(x):.17g}"


def _head(lines, ts, t_end):
    lines += ['  <LogCategories>', '    <Category name="logStatusError" description="errors of the FMI calls"/>',
              '  </LogCategories>',
              f'  <DefaultExperiment startTime="0.0" stopTime="{_num(t_end)}" stepSize="{_num(ts)}"/>',
              '  <ModelVariables>']


def model_description2(name, token, desc, ts, t_end, blocks, sources) -> str:
    """The FMI 2.0 ``modelDescription.xml`` of the exported FMU.

    Parameters
    ----------
    name : str
        The model identifier (the C prefix).
    token : str
        The guid (a UUID in braces, from the sources' hash).
    desc : str
        The model's description.
    ts : float
        The controller period: the default step size.
    t_end : float
        The default stop time.
    blocks : list of Variable
        The FMU's variables (`adaptfuzz.export.fmu_variables.variables`).
    sources : list of str
        The C files under ``sources/``.

    Returns
    -------
    str
        The XML text.
    """
    from ..version import __version__ as version  # noqa: PLC0415
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(name)} guid="{token}" description={quoteattr(desc)}',
             f'  generationTool="adaptfuzz {version}" variableNamingConvention="structured" numberOfEventIndicators="0">',
             f'  <CoSimulation modelIdentifier="{name}" canHandleVariableCommunicationStepSize="true"'
             ' canGetAndSetFMUstate="true" canSerializeFMUstate="true" canInterpolateInputs="false"'
             ' maxOutputDerivativeOrder="0" providesDirectionalDerivative="false">',
             '    <SourceFiles>', *(f'      <File name="{s}"/>' for s in sources), '    </SourceFiles>',
             '  </CoSimulation>']
    _head(lines, ts, t_end)
    index, input_idx, output_idx = 0, [], []
    for blk in blocks:
        for i, nm in enumerate(blk.names()):
            index += 1
            (input_idx if blk.causality == "input" else output_idx if blk.causality == "output" else []).append(index)
            init = f' initial="{blk.initial}"' if blk.initial else ""
            start = f' start="{_num(blk.start[i])}"' if blk.start is not None else ""
            lines += [f'    <!-- index {index} -->',
                      f'    <ScalarVariable name={quoteattr(nm)} valueReference="{blk.first + i}" causality="{blk.causality}"'
                      f' variability="{blk.variability}"{init} description={quoteattr(blk.description)}>',
                      f'      <Real{start}/>', '    </ScalarVariable>']
    deps = " ".join(map(str, input_idx))
    lines += ['  </ModelVariables>', '  <ModelStructure>', '    <Outputs>',
              *(f'      <Unknown index="{k}" dependencies=""/>' for k in output_idx), '    </Outputs>',
              '    <InitialUnknowns>', *(f'      <Unknown index="{k}" dependencies="{deps}"/>' for k in output_idx),
              '    </InitialUnknowns>', '  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(lines)


def model_description3(name, token, desc, ts, t_end, blocks, sources) -> str:
    """The FMI 3.0 ``modelDescription.xml`` of the exported FMU.

    Parameters
    ----------
    name : str
        The model identifier (the C prefix).
    token : str
        The instantiation token (a UUID in braces, from the sources' hash).
    desc : str
        The model's description.
    ts : float
        The controller period: the default step size.
    t_end : float
        The default stop time.
    blocks : list of Variable
        The FMU's variables (`adaptfuzz.export.fmu_variables.variables`).
    sources : list of str
        The C files under ``sources/``.

    Returns
    -------
    str
        The XML text.
    """
    from ..version import __version__ as version  # noqa: PLC0415
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="3.0" modelName={quoteattr(name)} instantiationToken="{token}"',
             f'  description={quoteattr(desc)} generationTool="adaptfuzz {version}" variableNamingConvention="structured">',
             f'  <CoSimulation modelIdentifier="{name}" canHandleVariableCommunicationStepSize="true"'
             ' canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"'
             ' providesIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>']
    _head(lines, ts, t_end)
    time_vr = len(blocks)
    lines.append(f'    <Float64 name="time" valueReference="{time_vr}" causality="independent" variability="continuous"'
                 ' description="simulation time (s)"/>')
    for blk in blocks:
        init = f' initial="{blk.initial}"' if blk.initial else ""
        start = f' start="{" ".join(_num(v) for v in blk.start)}"' if blk.start is not None else ""
        attrs = (f'name={quoteattr(blk.name)} valueReference="{blk.first}" causality="{blk.causality}"'
                 f' variability="{blk.variability}"{init}{start} description={quoteattr(blk.description)}')
        if blk.array:
            lines += [f'    <Float64 {attrs}>', f'      <Dimension start="{blk.count}"/>', '    </Float64>']
        else:
            lines.append(f'    <Float64 {attrs}/>')
    deps = " ".join(str(blk.first) for blk in blocks if blk.causality == "input")
    outs = [blk.first for blk in blocks if blk.causality == "output"]
    lines += ['  </ModelVariables>', '  <ModelStructure>',
              *(f'    <Output valueReference="{k}" dependencies=""/>' for k in outs),
              *(f'    <InitialUnknown valueReference="{k}" dependencies="{deps}"/>' for k in outs),
              '  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(lines)


def build_description3(name, sources) -> str:
    """The FMI 3.0 ``buildDescription.xml``: one C99 source file set.

    Parameters
    ----------
    name : str
        The model identifier.
    sources : list of str
        The C files under ``sources/``.

    Returns
    -------
    str
        The XML text.
    """
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', '<fmiBuildDescription fmiVersion="3.0">',
                      f'  <BuildConfiguration modelIdentifier="{name}">', '    <SourceFileSet language="C99">',
                      *(f'      <SourceFile name="{s}"/>' for s in sources), '    </SourceFileSet>',
                      '  </BuildConfiguration>', '</fmiBuildDescription>', ''])
