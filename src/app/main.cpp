// moldfill: direct simulation of mold filling by particle-laden polymer melts.
int main() { return 0; }
