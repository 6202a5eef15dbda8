# One file of a policy bundle, as its manifest lists it.
string path                # relative to the bundle directory
string sha256              # hex sha256 of data (the manifest's value; the receiver recomputes it)
uint8[] data
