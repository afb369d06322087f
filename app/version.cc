namespace furrow {
const char* Version() { return FURROW_VERSION; }
}  // namespace furrow
