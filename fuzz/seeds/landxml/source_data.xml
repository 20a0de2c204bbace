<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.landxml.org/schema/LandXML-1.2 http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd" version="1.2" date="1970-01-01" time="00:00:00">
  <Units>
    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars"/>
  </Units>
  <Application name="tinopt" version="0.1.0"/>
  <Surfaces>
    <Surface name="seed">
      <SourceData>
        <Boundaries>
<Boundary name="boundary 1" bndType="outer" edgeTrim="true"><PntList3D>5400012.5 500007.5 2 5400007.5 500012.5 7 5400002.5 500012.5 11 5400002.5 500017.5 12 5400007.5 500017.5 8 5400012.5 500017.5 4 5400012.5 500012.5 3 5400012.5 500007.5 2</PntList3D></Boundary>
<Boundary name="boundary 2" bndType="outer" edgeTrim="true"><PntList3D>5400007.5 500002.5 5 5400002.5 500002.5 9 5400002.5 500007.5 10 5400007.5 500002.5 5</PntList3D></Boundary>
        </Boundaries>
      </SourceData>
      <Definition surfType="TIN">
        <Pnts>
<P id="1">5400012.5 500007.5 2</P>
<P id="2">5400012.5 500012.5 3</P>
<P id="3">5400012.5 500017.5 4</P>
<P id="4">5400007.5 500002.5 5</P>
<P id="5">5400007.5 500012.5 7</P>
<P id="6">5400007.5 500017.5 8</P>
<P id="7">5400002.5 500002.5 9</P>
<P id="8">5400002.5 500007.5 10</P>
<P id="9">5400002.5 500012.5 11</P>
<P id="10">5400002.5 500017.5 12</P>
        </Pnts>
        <Faces>
<F>7 8 4</F>
<F>5 6 2</F>
<F>1 5 2</F>
<F>9 10 5</F>
<F>2 6 3</F>
<F>5 10 6</F>
        </Faces>
      </Definition>
    </Surface>
  </Surfaces>
</LandXML>
