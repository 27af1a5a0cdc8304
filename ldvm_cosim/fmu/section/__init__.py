"""The typical-section FMU (``LdvmSection``).

Its variable table, its parameters and the adapter that drives
:class:`~ldvm_cosim.structure.section.TypicalSection` behind the FMI calls.
"""
