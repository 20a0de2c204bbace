<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE LandXML [ <!ENTITY e "x"> ]>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
  <Units><Metric linearUnit="meter" areaUnit="squareMeter"/></Units>
  <CoordinateSystem epsgCode="25832" name="a &amp; b &#x41;"/>
  <!-- a comment -->
  <Surfaces>
    <Surface name="grid"><Definition surfType="grid"/></Surface>
    <Surface name="ground">
      <Definition surfType="TIN">
        <Pnts>
          <P id="10">0 0 0</P><P id="11">0 1 0.5</P>
          <P id="12">1 1 1</P>
          <P id="13"><![CDATA[1 0 0.5]]></P>
          <P id="14">5 5 5</P>
        </Pnts>
        <Faces>
          <F>10 11 12</F>
          <F>10 12 13</F>
          <F i="1">12 13 14</F>
        </Faces>
      </Definition>
    </Surface>
  </Surfaces>
</LandXML>
