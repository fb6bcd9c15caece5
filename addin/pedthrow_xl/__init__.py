"""pedthrow_xl: the Excel add-in (xlwings UDFs) over the pedthrow core."""
