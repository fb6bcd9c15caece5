"""pedthrow_workbooks: openpyxl generator of the pedthrow template workbooks."""
