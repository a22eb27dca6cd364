Header header
int8 count
