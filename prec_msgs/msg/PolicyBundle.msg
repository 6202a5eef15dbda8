# The K validated policies of one learner run (published latched). It carries the whole bundle
# directory: the signed manifest, its signature and every file the manifest lists, so a
# receiver verifies exactly what the learner signed and can store it as a bundle directory.
std_msgs/Header header
string run_id
string env
uint32 k
string manifest            # manifest.json byte for byte (the signed text: files, sha256, validation flags)
uint8[] signature          # manifest.sig: Ed25519 detached signature of manifest (64 bytes)
string bundle_dir          # where the learner wrote the bundle (a hint for people; not trusted)
PolicyArtifact[] policies
BundleFile[] files         # the manifest's other files (encoder, report, assignment table)
