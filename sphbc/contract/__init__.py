"""The contract between the core and a boundary scheme: the hook specifications
(:mod:`.hookspecs`), the scheme registry and its plugin loading (:mod:`.registry`), the
parameter declarations (:mod:`.params`) and the particle arrays a hook receives
(:mod:`.particles`)."""
